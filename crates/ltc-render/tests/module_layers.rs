//! The modules of `src/` form layers: no module imports one that, directly or through others,
//! imports it back. Read from the sources: every `crate::` path of a module's files, the root's
//! re-exports (`crate::Light`) resolved to the module that defines them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The top-level modules of `src/` and their files (a module's folder, whole).
fn modules(src: &Path) -> BTreeMap<String, Vec<PathBuf>> {
    let mut out: BTreeMap<String, Vec<PathBuf>> = BTreeMap::new();
    for e in std::fs::read_dir(src).expect("src").flatten() {
        let path = e.path();
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if name == "lib" || name == "bin" {
            continue;
        }
        if path.is_dir() {
            let mut files = vec![];
            let mut dirs = vec![path];
            while let Some(d) = dirs.pop() {
                for f in std::fs::read_dir(&d).expect("folder").flatten() {
                    let p = f.path();
                    if p.is_dir() {
                        dirs.push(p);
                    } else if p.extension().is_some_and(|x| x == "rs") {
                        files.push(p);
                    }
                }
            }
            out.entry(name).or_default().extend(files);
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.entry(name).or_default().push(path);
        }
    }
    out
}

/// The root's re-exports: a name exported by `pub use module::...` in lib.rs, and its module.
fn root_exports(lib: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    // Join the multi-line `pub use` items, then read each.
    let flat = lib.replace('\n', " ");
    for item in flat.split(';') {
        let Some(rest) = item.trim().strip_prefix("pub use ") else { continue };
        let Some((module, names)) = rest.split_once("::") else { continue };
        let names = names.trim().trim_start_matches('{').trim_end_matches('}');
        for n in names.split(',') {
            let n = n.trim().rsplit("::").next().unwrap_or_default().trim();
            if !n.is_empty() {
                out.insert(n.to_string(), module.trim().to_string());
            }
        }
    }
    out
}

/// The first path segments after `crate::` in a text, with `crate::{a, b::c}` groups opened.
fn crate_paths(text: &str) -> Vec<String> {
    let mut out = vec![];
    let code: String =
        text.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
    let mut rest = code.as_str();
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let seg: String =
                    item.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !seg.is_empty() {
                    out.push(seg);
                }
            }
        } else {
            let seg: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            out.push(seg);
        }
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("lib.rs");
    let exports = root_exports(&lib);
    let mods = modules(&src);
    let mut g = BTreeMap::new();
    for (name, files) in &mods {
        let mut deps = BTreeSet::new();
        for f in files {
            let text = std::fs::read_to_string(f).expect("source");
            // A module's unit tests may reach anywhere; they are not a layer.
            let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or_default();
            for seg in crate_paths(text) {
                let module = if mods.contains_key(&seg) { Some(seg) } else { exports.get(&seg).cloned() };
                if let Some(m) = module.filter(|m| m != name && mods.contains_key(m)) {
                    deps.insert(m);
                }
            }
        }
        g.insert(name.clone(), deps);
    }
    g
}

/// A cycle through `start`, if there is one.
fn cycle_through(g: &BTreeMap<String, BTreeSet<String>>, start: &str) -> Option<Vec<String>> {
    let mut stack = vec![(start.to_string(), vec![start.to_string()])];
    let mut seen = BTreeSet::new();
    while let Some((at, path)) = stack.pop() {
        for next in g.get(&at).into_iter().flatten() {
            if next == start {
                let mut p = path.clone();
                p.push(start.to_string());
                return Some(p);
            }
            if seen.insert(next.clone()) {
                let mut p = path.clone();
                p.push(next.clone());
                stack.push((next.clone(), p));
            }
        }
    }
    None
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let g = graph();
    assert!(g.len() > 10, "the modules were not read: {g:?}");
    assert!(g["renderer"].contains("passes") && g["passes"].contains("frame"), "{g:?}");
    let cycles: Vec<String> = g.keys().filter_map(|m| cycle_through(&g, m)).map(|c| c.join(" → ")).collect();
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

/// The check can fail: a graph with a cycle has one.
#[test]
fn a_cycle_is_found() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["c".to_string()]));
    g.insert("c".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycle_through(&g, "a").map(|c| c.len()), Some(4));
    assert_eq!(
        crate_paths("use crate::{frame::Frame, Light};\nlet x = crate::passes::X;"),
        ["frame", "Light", "passes"]
    );
}
