//! `ltc-fit`: fit, inspect and check LTC tables.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use ltc_fit::fit::{fit_table, FitConfig, Objective};
use ltc_fit::report::{evaluate, evaluation_points, heat_map, summarize, PointError};
use ltc_fit::{embedded_table, io, Lobe, LtcTable};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "ltc-fit", version, about = "Fit and inspect LTC tables for point lights")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum LobeArg {
    Specular,
    Diffuse,
}

impl From<LobeArg> for Lobe {
    fn from(l: LobeArg) -> Self {
        match l {
            LobeArg::Specular => Lobe::Specular,
            LobeArg::Diffuse => Lobe::Diffuse,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum ObjectiveArg {
    /// Pointwise L1 over the upper hemisphere (point lights; default).
    L1,
    /// Heitz et al.'s L3 (area lights).
    L3,
}

#[derive(Subcommand)]
enum Command {
    /// Fit the specular and diffuse tables and write `ltc.exr`, `ggx_specular.ltcb`, `burley_diffuse.ltcb`.
    Fit {
        /// Output folder (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Nodes along the roughness axis.
        #[arg(long, default_value_t = 64)]
        roughness_nodes: usize,
        /// Nodes along the view-angle axis.
        #[arg(long, default_value_t = 64)]
        theta_nodes: usize,
        /// The error measure minimized at each node.
        #[arg(long, value_enum, default_value_t = ObjectiveArg::L1)]
        objective: ObjectiveArg,
        /// Directions in each node's objective.
        #[arg(long, default_value_t = 4096)]
        samples: u32,
        /// Worker threads (default: all cores). The output does not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Fit only one lobe.
        #[arg(long, value_enum)]
        lobe: Option<LobeArg>,
    },
    /// Read `roughness cos_theta` lines on stdin; print the interpolated
    /// `m00 m01 m02 m10 m11 m12 m20 m21 m22 magnitude fresnel` as the shaders sample it.
    Lookup {
        #[arg(long, value_enum)]
        lobe: LobeArg,
        /// A `.ltcb` or `.exr` table (default: the tables the renderer embeds).
        #[arg(long)]
        table: Option<PathBuf>,
    },
    /// Print a table as CSV, one row per node.
    ExportCsv {
        #[arg(long, value_enum)]
        lobe: LobeArg,
        /// A `.ltcb` or `.exr` table (default: the embedded one).
        #[arg(long)]
        table: Option<PathBuf>,
    },
    /// Accuracy report against the exact lobe: per-point CSV, PNG heat maps and a summary.
    Report {
        #[arg(long, value_enum)]
        lobe: LobeArg,
        /// A `.ltcb` or `.exr` table (default: the embedded one).
        #[arg(long)]
        table: Option<PathBuf>,
        /// Output folder for `<lobe>_errors.csv` and the heat maps.
        #[arg(long)]
        out: PathBuf,
        /// Directions per technique in each relL1 estimate.
        #[arg(long, default_value_t = 4096)]
        samples: u32,
        /// Also evaluate the published ltc_code table (specular only) on the same points.
        #[arg(long)]
        published: bool,
    },
}

fn load(lobe: Lobe, table: &Option<PathBuf>) -> Result<LtcTable> {
    Ok(match table {
        Some(p) => io::read_table(p, lobe)?,
        None => embedded_table(lobe),
    })
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Fit { out, roughness_nodes, theta_nodes, objective, samples, threads, lobe } => {
            if !(2..=4096).contains(&roughness_nodes) || !(2..=4096).contains(&theta_nodes) {
                bail!("--roughness-nodes and --theta-nodes must be between 2 and 4096");
            }
            if samples < 64 {
                bail!("--samples must be at least 64");
            }
            if threads == Some(0) {
                bail!("--threads must be at least 1");
            }
            let config = FitConfig {
                n_roughness: roughness_nodes,
                n_theta: theta_nodes,
                objective: match objective {
                    ObjectiveArg::L1 => Objective::PointL1,
                    ObjectiveArg::L3 => Objective::AreaL3,
                },
                samples,
                ..FitConfig::default()
            };
            let lobes: Vec<Lobe> = match lobe {
                Some(l) => vec![l.into()],
                None => Lobe::ALL.to_vec(),
            };
            std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build()?;
            let mut tables = vec![];
            for lobe in lobes {
                let bar = indicatif::ProgressBar::new((roughness_nodes * theta_nodes) as u64);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(&format!(
                        "{:>8} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} nodes",
                        lobe.name()
                    ))
                    .expect("a valid progress template"),
                );
                let t = pool.install(|| fit_table(lobe, &config, &|n| bar.inc(n as u64)));
                bar.finish();
                let file = out.join(match lobe {
                    Lobe::Specular => "ggx_specular.ltcb",
                    Lobe::Diffuse => "burley_diffuse.ltcb",
                });
                io::write_table(&file, &t)?;
                eprintln!("wrote {}", file.display());
                tables.push(t);
            }
            let exr = out.join("ltc.exr");
            io::write_exr(&exr, &tables.iter().collect::<Vec<_>>())?;
            eprintln!("wrote {}", exr.display());
        }
        Command::Lookup { lobe, table } => {
            let t = load(lobe.into(), &table)?;
            let stdin = std::io::stdin();
            let mut out = std::io::stdout().lock();
            for (i, line) in stdin.lock().lines().enumerate() {
                let line = line.context("cannot read stdin")?;
                if line.trim().is_empty() {
                    continue;
                }
                let v: Vec<&str> = line.split_whitespace().collect();
                let parse = |s: &str| -> Result<f64> {
                    s.parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .with_context(|| format!("line {}: `{s}` is not a finite number", i + 1))
                };
                if v.len() != 2 {
                    bail!("line {}: expected `roughness cos_theta`, got `{line}`", i + 1);
                }
                let (r, c) = (parse(v[0])?, parse(v[1])?);
                if !(0.0..=1.0).contains(&r) || !(0.0..=1.0).contains(&c) {
                    bail!("line {}: roughness and cos_theta must be in [0, 1]", i + 1);
                }
                let s = t.lookup(r, c);
                let m = s.ltc.inverse_rows();
                let fields: Vec<String> =
                    m.iter().chain([s.magnitude, s.fresnel].iter()).map(|x| format!("{x:.9e}")).collect();
                writeln!(out, "{}", fields.join(" "))?;
            }
        }
        Command::ExportCsv { lobe, table } => {
            let t = load(lobe.into(), &table)?;
            std::io::stdout().lock().write_all(io::to_csv(&t).as_bytes())?;
        }
        Command::Report { lobe, table, out, samples, published } => {
            let lobe: Lobe = lobe.into();
            if samples < 64 {
                bail!("--samples must be at least 64");
            }
            let t = load(lobe, &table)?;
            std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
            report(&t, &out, samples, lobe.name())?;
            if published {
                if lobe != Lobe::Specular {
                    bail!("--published compares the specular table only");
                }
                let p = ltc_fit::reference::load_ltc_code(&ltc_fit::reference::ltc_code_csv_path())?;
                report(&p, &out, samples, "ltc_code_specular")?;
            }
        }
    }
    Ok(())
}

fn report(t: &LtcTable, out: &Path, samples: u32, name: &str) -> Result<()> {
    let full = match t.lobe() {
        Lobe::Specular => evaluation_points(t, (0.0, 1.0), 80.0),
        Lobe::Diffuse => evaluation_points(t, (0.0, 1.0), 88.0),
    };
    let errors = evaluate(t, &full, samples);
    let mut csv = String::from("roughness,cos_theta,at_node,rel_l1,peak_ratio\n");
    for e in &errors {
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            e.roughness, e.cos_theta, e.at_node, e.rel_l1, e.peak_ratio
        ));
    }
    let csv_path = out.join(format!("{name}_errors.csv"));
    std::fs::write(&csv_path, csv).with_context(|| format!("cannot write {}", csv_path.display()))?;
    let png = out.join(format!("{name}_rel_l1.png"));
    heat_map(&errors, t, |e| e.rel_l1, 0.3, 4)
        .save(&png)
        .with_context(|| format!("cannot write {}", png.display()))?;
    let png2 = out.join(format!("{name}_peak_error.png"));
    heat_map(&errors, t, |e| (e.peak_ratio - 1.0).abs(), 0.2, 4)
        .save(&png2)
        .with_context(|| format!("cannot write {}", png2.display()))?;
    let pick = |f: &dyn Fn(&PointError) -> bool| -> Vec<PointError> {
        errors.iter().copied().filter(|e| f(e)).collect()
    };
    let line = |label: &str, set: &[PointError]| {
        let s = summarize(&set.iter().map(|e| e.rel_l1).collect::<Vec<_>>());
        println!(
            "{name:<18} {label:<44} n={:<5} relL1 mean {:.4} median {:.4} p90 {:.4} max {:.4}",
            set.len(),
            s.mean,
            s.median,
            s.p90,
            s.max
        );
    };
    match t.lobe() {
        Lobe::Specular => {
            let dom = |e: &PointError| e.roughness >= 0.1 - 1e-9;
            line("r 0.1-1, θ 0-80°, nodes", &pick(&|e| dom(e) && e.at_node));
            line("r 0.1-1, θ 0-80°, between nodes", &pick(&|e| dom(e) && !e.at_node));
            line("r 0.1-1, θ 0-80°, all", &pick(&|e| dom(e)));
            let low = pick(&|e| e.roughness >= 0.02 && e.roughness <= 0.1 + 1e-9);
            let peaks: Vec<f64> = low.iter().map(|e| e.peak_ratio).collect();
            let (lo, hi) = peaks.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &p| (a.min(p), b.max(p)));
            println!(
                "{name:<18} r 0.02-0.1, θ 0-80°: peak ratio min {lo:.4} max {hi:.4} (n={})",
                peaks.len()
            );
        }
        Lobe::Diffuse => {
            line("r 0-1, θ 0-88°, nodes", &pick(&|e| e.at_node));
            line("r 0-1, θ 0-88°, between nodes", &pick(&|e| !e.at_node));
            line("r 0-1, θ 0-88°, all", &errors);
        }
    }
    eprintln!("wrote {}, {}, {}", csv_path.display(), png.display(), png2.display());
    Ok(())
}
