//! A reader of the shader dumps Mesa's RADV prints with `RADV_DEBUG=shaders,shaderstats`: for
//! each shader, its NIR, ACO's IR, the final AMD disassembly (`disasm:`) and the statistics
//! block (`*** SHADER STATS ***`). Only the disassembly and the statistics are read.
//!
//! The light loop of a kernel is found from its back edge (a branch to a block at or before the
//! branching one); the loop's instructions are classified and counted, and divided by the number
//! of lights one iteration fetches, so an unrolled loop gives per-light figures too.

use std::collections::BTreeMap;

/// One shader of a dump.
#[derive(Clone, Debug, Default)]
pub struct Shader {
    /// ACO's stage line, e.g. `SW (CS), HW (COMPUTE_SHADER)`.
    pub stage: String,
    /// The disassembly, block by block, in program order.
    pub blocks: Vec<Block>,
    /// The statistics block: `VGPRs`, `SGPRs`, `Subgroups per SIMD`, `Instructions`, …
    pub stats: BTreeMap<String, u64>,
}

/// A basic block of the disassembly.
#[derive(Clone, Debug, Default)]
pub struct Block {
    /// The block's number (`BB7:` is 7).
    pub id: u32,
    /// Its instructions, without the encoding comment.
    pub instructions: Vec<String>,
}

/// Parses every shader of a dump, in the order the driver compiled them.
pub fn parse_dump(text: &str) -> Vec<Shader> {
    let mut shaders = vec![];
    for section in text.split("ACO shader stage: ").skip(1) {
        let stage = section.lines().next().unwrap_or_default().trim().to_string();
        let mut shader = Shader { stage, ..Default::default() };
        let Some((_, after)) = section.split_once("disasm:\n") else {
            shaders.push(shader);
            continue;
        };
        let (disasm, rest) = after.split_once("*** SHADER STATS ***").unwrap_or((after, ""));
        for line in disasm.lines() {
            let line = line.trim();
            if let Some(id) = line.strip_prefix("BB").and_then(|l| l.strip_suffix(':')) {
                if let Ok(id) = id.parse() {
                    shader.blocks.push(Block { id, instructions: vec![] });
                }
                continue;
            }
            let code = line.split(';').next().unwrap_or_default().trim();
            if code.is_empty() || !code.starts_with(|c: char| c.is_ascii_lowercase()) {
                continue;
            }
            if shader.blocks.is_empty() {
                shader.blocks.push(Block { id: 0, instructions: vec![] });
            }
            if let Some(b) = shader.blocks.last_mut() {
                b.instructions.push(code.to_string());
            }
        }
        for line in rest.lines().take_while(|l| !l.starts_with("****")) {
            if let Some((k, v)) = line.split_once(':') {
                if let Ok(v) = v.trim().parse() {
                    shader.stats.insert(k.trim().to_string(), v);
                }
            }
        }
        shaders.push(shader);
    }
    shaders
}

/// What an instruction is, for counting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// A vector ALU instruction that is not transcendental.
    Valu,
    /// A transcendental VALU instruction (rcp, rsq, sqrt, exp, log, sin, cos): quarter rate.
    Transcendental,
    /// A scalar ALU instruction, branches included.
    Salu,
    /// A scalar memory load (`s_load_*`, `s_buffer_load_*`).
    Smem,
    /// A vector memory access (`buffer_*`, `global_*`, `image_*`, …).
    Vmem,
    /// A wait on a memory counter (`s_waitcnt`, `s_waitcnt_vscnt`, `s_wait_*`).
    Wait,
    /// Anything else: scheduling hints, `s_nop`, LDS, exports, the end of the program.
    Other,
}

/// Classifies an instruction by its opcode.
pub fn classify(instruction: &str) -> Class {
    let op = instruction.split_whitespace().next().unwrap_or_default();
    const TRANSCENDENTAL: [&str; 8] =
        ["v_rcp_", "v_rsq_", "v_sqrt_", "v_exp_", "v_log_", "v_sin_", "v_cos_", "v_rcp_iflag_"];
    if op.starts_with("v_") {
        if TRANSCENDENTAL.iter().any(|t| op.starts_with(t)) {
            return Class::Transcendental;
        }
        return Class::Valu;
    }
    // `s_waitcnt_depctr` waits on an ALU hazard, not on memory.
    if (op.starts_with("s_waitcnt") || op.starts_with("s_wait_")) && op != "s_waitcnt_depctr" {
        return Class::Wait;
    }
    if op.starts_with("s_load_") || op.starts_with("s_buffer_load_") {
        return Class::Smem;
    }
    const NOT_SALU: [&str; 10] = [
        "s_delay_alu",
        "s_waitcnt_depctr",
        "s_nop",
        "s_sendmsg",
        "s_endpgm",
        "s_clause",
        "s_set_inst_prefetch_distance",
        "s_code_end",
        "s_setprio",
        "s_dcache",
    ];
    if op.starts_with("s_") {
        if NOT_SALU.iter().any(|n| op.starts_with(n)) {
            return Class::Other;
        }
        return Class::Salu;
    }
    const VMEM: [&str; 6] = ["buffer_", "global_", "image_", "tbuffer_", "flat_", "scratch_"];
    if VMEM.iter().any(|m| op.starts_with(m)) {
        return Class::Vmem;
    }
    Class::Other
}

/// Instruction counts of a stretch of code.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counts {
    /// Full-rate VALU instructions.
    pub valu: f64,
    /// Transcendental VALU instructions.
    pub transcendental: f64,
    /// SALU instructions (branches included).
    pub salu: f64,
    /// Scalar memory loads.
    pub smem: f64,
    /// Vector memory accesses.
    pub vmem: f64,
    /// Wait instructions of any counter.
    pub waits: f64,
    /// Waits on the scalar-memory counter (`lgkmcnt` / `kmcnt`).
    pub smem_waits: f64,
}

impl Counts {
    /// Counts a list of instructions.
    fn of<'a>(instructions: impl IntoIterator<Item = &'a String>) -> Self {
        let mut c = Counts::default();
        for i in instructions {
            match classify(i) {
                Class::Valu => c.valu += 1.0,
                Class::Transcendental => c.transcendental += 1.0,
                Class::Salu => c.salu += 1.0,
                Class::Smem => c.smem += 1.0,
                Class::Vmem => c.vmem += 1.0,
                Class::Wait => {
                    c.waits += 1.0;
                    if i.contains("lgkmcnt") || i.starts_with("s_wait_kmcnt") {
                        c.smem_waits += 1.0;
                    }
                }
                Class::Other => {}
            }
        }
        c
    }

    /// Returns the VALU cycles per wave under the report's model: a full-rate VALU instruction issues in
    /// one cycle, a transcendental one in four (quarter rate); dual issue, co-issue of
    /// transcendentals and memory latency are not modelled.
    pub fn valu_cycles(&self) -> f64 {
        self.valu + 4.0 * self.transcendental
    }

    /// Adds the two counts (`sign` 1) or takes the second from the first (`sign` -1).
    fn combine(&self, o: &Counts, sign: f64) -> Self {
        Counts {
            valu: self.valu + sign * o.valu,
            transcendental: self.transcendental + sign * o.transcendental,
            salu: self.salu + sign * o.salu,
            smem: self.smem + sign * o.smem,
            vmem: self.vmem + sign * o.vmem,
            waits: self.waits + sign * o.waits,
            smem_waits: self.smem_waits + sign * o.smem_waits,
        }
    }

    /// Adds both counts together.
    fn plus(&self, o: &Counts) -> Self {
        self.combine(o, 1.0)
    }

    /// Takes `o`'s counts from these.
    fn minus(&self, o: &Counts) -> Self {
        self.combine(o, -1.0)
    }

    /// Divides every count by `n`.
    fn per(&self, n: f64) -> Self {
        Counts {
            valu: self.valu / n,
            transcendental: self.transcendental / n,
            salu: self.salu / n,
            smem: self.smem / n,
            vmem: self.vmem / n,
            waits: self.waits / n,
            smem_waits: self.smem_waits / n,
        }
    }
}

/// A loop of a shader: blocks `first..=last` (indices into [`Shader::blocks`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Loop {
    /// The loop header: the target of the back edge.
    pub first: usize,
    /// The block holding the back edge.
    pub last: usize,
}

/// Returns the branch target of an instruction, if it is a branch.
fn branch_target(instruction: &str) -> Option<u32> {
    let mut parts = instruction.split_whitespace();
    let op = parts.next()?;
    if !(op == "s_branch" || op.starts_with("s_cbranch")) {
        return None;
    }
    parts.next()?.strip_prefix("BB")?.parse().ok()
}

/// Finds every loop of a shader, by its back edges, outermost first.
pub fn loops(shader: &Shader) -> Vec<Loop> {
    let index: BTreeMap<u32, usize> = shader.blocks.iter().enumerate().map(|(i, b)| (b.id, i)).collect();
    let mut out = vec![];
    for (i, b) in shader.blocks.iter().enumerate() {
        for target in b.instructions.iter().filter_map(|x| branch_target(x)) {
            if let Some(&t) = index.get(&target) {
                if t <= i {
                    out.push(Loop { first: t, last: i });
                }
            }
        }
    }
    out.sort_by_key(|l| (l.first, std::cmp::Reverse(l.last)));
    out.dedup_by_key(|l| l.first);
    out
}

impl Shader {
    /// Returns the instructions of blocks `first..=last`.
    fn instructions(&self, first: usize, last: usize) -> impl Iterator<Item = &String> {
        self.blocks[first..=last].iter().flat_map(|b| b.instructions.iter())
    }

    /// Finds the light loop: the loop with the most VALU work (a lighting kernel has one).
    pub fn light_loop(&self) -> Option<Loop> {
        loops(self).into_iter().max_by(|a, b| {
            let w = |l: &Loop| Counts::of(self.instructions(l.first, l.last)).valu_cycles();
            w(a).total_cmp(&w(b))
        })
    }

    /// Counts everything outside a loop: the per-pixel set-up and the final store.
    fn outside(&self, l: Loop) -> Counts {
        let inside = Counts::of(self.instructions(l.first, l.last));
        Counts::of(self.instructions(0, self.blocks.len().saturating_sub(1))).minus(&inside)
    }
}

/// Counts the lights one iteration of a loop fetches. A light the whole wave shares (the
/// brute-force loop) is one 256-bit scalar buffer load (a 512-bit one holds two); lights that
/// differ per lane (the clustered loop) are each reached through one 32-bit index load from the
/// cluster list. A loop that fetches neither (a directional light's loop reads only parts of
/// its records) counts its [`counter_step`]; one without a counter, one light per iteration.
fn lights_per_iteration<'a>(instructions: impl IntoIterator<Item = &'a String>) -> u32 {
    let instructions: Vec<&String> = instructions.into_iter().collect();
    let (mut scalar, mut indices) = (0, 0);
    for i in &instructions {
        let op = i.split_whitespace().next().unwrap_or_default();
        scalar += match op {
            "s_buffer_load_b256" | "s_buffer_load_dwordx8" => 1,
            "s_buffer_load_b512" | "s_buffer_load_dwordx16" => 2,
            _ => 0,
        };
        indices += u32::from(matches!(
            op,
            "buffer_load_b32" | "buffer_load_dword" | "global_load_b32" | "global_load_dword"
        ));
    }
    if scalar > 0 {
        scalar
    } else if indices > 0 {
        indices
    } else {
        counter_step(instructions).unwrap_or(1)
    }
}

/// Reads the step of a loop's counter: the constant that the loop adds to a scalar register its exit
/// test compares (`s_cmp_* sN, …` and `s_add_u32 sN, sN, 4` or `s_addk_i32 sN, 0x4`).
pub fn counter_step<'a>(instructions: impl IntoIterator<Item = &'a String>) -> Option<u32> {
    let instructions: Vec<&String> = instructions.into_iter().collect();
    let operands = |i: &str| -> Vec<String> {
        i.split_once(char::is_whitespace)
            .map(|(_, rest)| rest.split(',').map(|o| o.trim().to_string()).collect())
            .unwrap_or_default()
    };
    let immediate = |o: &str| match o.strip_prefix("0x") {
        Some(hex) => u32::from_str_radix(hex, 16).ok(),
        None => o.parse().ok(),
    };
    let compared: Vec<String> = instructions
        .iter()
        .filter(|i| i.starts_with("s_cmp_"))
        .flat_map(|i| operands(i))
        .filter(|o| o.starts_with('s') && !o.contains('['))
        .collect();
    instructions.iter().rev().find_map(|i| {
        let op = i.split_whitespace().next()?;
        let o = operands(i);
        let (register, step) = match (op, o.as_slice()) {
            ("s_add_u32" | "s_add_i32", [d, a, k]) if d == a => (d, immediate(k)?),
            ("s_addk_i32", [d, k]) => (d, immediate(k)?),
            _ => return None,
        };
        compared.contains(register).then_some(step)
    })
}

/// The per-light figures of a lighting kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelCost {
    /// Per light, on the path of a light that reaches the shading point.
    pub per_light: Counts,
    /// Lights fetched per loop iteration (1 unless the loop is unrolled or grouped).
    pub lights_per_iteration: u32,
    /// Per pixel, outside the loop.
    pub setup: Counts,
    /// VGPRs the kernel allocates.
    pub vgprs: u64,
    /// Waves per SIMD the driver reports.
    pub waves_per_simd: u64,
}

impl KernelCost {
    /// Returns the same costs for a loop known to take `n` lights per iteration (an area light's
    /// loop, one light per iteration, whose record and shape loads the load count would take for
    /// two lights).
    pub fn with_lights_per_iteration(self, n: u32) -> Self {
        let scale = f64::from(n.max(1)) / f64::from(self.lights_per_iteration.max(1));
        Self { per_light: self.per_light.per(scale), lights_per_iteration: n.max(1), ..self }
    }
}

/// Measures the costs of a kernel that loops over one or more light types in turn (in type
/// order, `ltc_render::LightType::ALL`), one per type in program order: each type has one top-level
/// loop, which fetches [`KernelCost::lights_per_iteration`] lights per iteration (the lights that do not fill a
/// group are shaded before it, outside any loop, and count as set-up). `None` without a loop.
pub fn typed_kernel_costs(shader: &Shader) -> Option<Vec<KernelCost>> {
    let all = loops(shader);
    let top: Vec<Loop> = all
        .iter()
        .copied()
        .filter(|l| !all.iter().any(|o| o != l && o.first <= l.first && l.last <= o.last))
        .collect();
    if top.is_empty() {
        return None;
    }
    let mut inside = Counts::default();
    for l in &top {
        inside = inside.plus(&Counts::of(shader.instructions(l.first, l.last)));
    }
    let everything = Counts::of(shader.instructions(0, shader.blocks.len().saturating_sub(1)));
    let setup = everything.minus(&inside);
    Some(top.iter().map(|&l| loop_cost(shader, l, setup)).collect())
}

/// Measures the cost of a lighting kernel with one light loop, or `None` when it has no loop.
pub fn kernel_cost(shader: &Shader) -> Option<KernelCost> {
    let l = shader.light_loop()?;
    Some(loop_cost(shader, l, shader.outside(l)))
}

/// Measures the per-light cost of one loop of a shader, with the kernel's set-up and registers.
fn loop_cost(shader: &Shader, l: Loop, setup: Counts) -> KernelCost {
    let lights = lights_per_iteration(shader.instructions(l.first, l.last));
    KernelCost {
        per_light: Counts::of(shader.instructions(l.first, l.last)).per(f64::from(lights)),
        lights_per_iteration: lights,
        setup,
        vgprs: shader.stats.get("VGPRs").copied().unwrap_or(0),
        waves_per_simd: shader.stats.get("Subgroups per SIMD").copied().unwrap_or(0),
    }
}
