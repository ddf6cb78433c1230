//! The ISA report's reader of RADV's shader dumps, on a committed sample of real output (Mesa
//! 25.0.7's ACO for navi31: the LTC kernel of the brute-force and of the clustered loop, with
//! their NIR and ACO IR), and on small hand-written loops.

use isa_report::aco::{self, classify, kernel_cost, loops, parse_dump, Class};

const SAMPLE: &str = include_str!("../sample/navi31_ltc_brute_force_and_clustered.txt");

#[test]
fn the_sample_holds_two_compute_shaders_with_their_statistics() {
    let shaders = parse_dump(SAMPLE);
    assert_eq!(shaders.len(), 2);
    for s in &shaders {
        assert_eq!(s.stage, "SW (CS), HW (COMPUTE_SHADER)");
        assert!(s.blocks.len() > 5, "{} blocks", s.blocks.len());
        assert_eq!(s.stats.get("VGPRs"), Some(&48));
        assert!(s.stats.contains_key("Instructions"));
        // The IR before `disasm:` is not read as instructions.
        assert!(s.blocks.iter().flat_map(|b| &b.instructions).all(|i| !i.starts_with("p_")));
    }
}

#[test]
fn the_light_loop_is_found_from_its_back_edge_and_counted() {
    let shaders = parse_dump(SAMPLE);
    let brute = &shaders[0];
    let l = brute.light_loop().expect("a loop");
    let (header, latch) = (&brute.blocks[l.first], &brute.blocks[l.last]);
    let back = latch.instructions.last().expect("a branch");
    assert_eq!(back, &format!("s_branch BB{}", header.id), "the latch ends with the back edge");
    let cost = kernel_cost(brute).expect("cost");
    assert_eq!(cost.lights_per_iteration, 1);
    let c = cost.per_light;
    assert_eq!((c.valu, c.transcendental, c.salu, c.smem, c.vmem), (54.0, 4.0, 20.0, 2.0, 0.0));
    assert_eq!(c.valu_cycles(), 70.0);
    // The clustered loop reads the light index and the light per lane.
    let clustered = kernel_cost(&shaders[1]).expect("cost");
    assert_eq!(clustered.per_light.vmem, 3.0);
    assert_eq!(clustered.lights_per_iteration, 1);
}

#[test]
fn opcodes_are_classified() {
    for (op, class) in [
        ("v_fmac_f32_e32 v14, v11, v23", Class::Valu),
        ("v_rcp_f32_e32 v34, v34", Class::Transcendental),
        ("v_sqrt_f32_e32 v32, v32", Class::Transcendental),
        ("v_rsq_f32_e32 v1, v2", Class::Transcendental),
        ("s_add_u32 s11, s11, 1", Class::Salu),
        ("s_cbranch_execz BB32", Class::Salu),
        ("s_buffer_load_b256 s[16:23], s[12:15], s8", Class::Smem),
        ("s_load_dwordx4 s[12:15], s[6:7], 0x0", Class::Smem),
        ("buffer_load_b128 v[8:11], v2, s[4:7], 0 offen", Class::Vmem),
        ("s_waitcnt lgkmcnt(0)", Class::Wait),
        ("s_delay_alu instid0(VALU_DEP_1)", Class::Other),
    ] {
        assert_eq!(classify(op), class, "{op}");
    }
}

/// A loop that fetches two lights per iteration (unrolled by two) counts half its body per light.
#[test]
fn an_unrolled_loop_is_divided_by_the_lights_it_fetches() {
    let body = |lights: usize| {
        let mut s = String::from(
            "ACO shader stage: SW (CS), HW (COMPUTE_SHADER)\ndisasm:\nBB0:\n\ts_mov_b32 s0, 0\nBB1:\n",
        );
        for k in 0..lights {
            s.push_str(&format!("\ts_buffer_load_b256 s[16:23], s[12:15], 0x{:x}\n", 32 * k));
            s.push_str("\ts_waitcnt lgkmcnt(0)\n\tv_sub_f32_e32 v1, s16, v2\n\tv_rcp_f32_e32 v3, v1\n");
        }
        s.push_str("\ts_add_u32 s0, s0, 1\n\ts_cmp_ge_u32 s0, s1\n\ts_cbranch_scc0 BB1\nBB2:\n\ts_endpgm\n");
        s.push_str("\n*** SHADER STATS ***\nVGPRs: 8\n********************\n");
        s
    };
    let one = kernel_cost(&parse_dump(&body(1))[0]).expect("cost");
    let two = kernel_cost(&parse_dump(&body(2))[0]).expect("cost");
    assert_eq!((one.lights_per_iteration, two.lights_per_iteration), (1, 2));
    assert_eq!(two.per_light.valu, one.per_light.valu);
    assert_eq!(two.per_light.transcendental, one.per_light.transcendental);
    assert_eq!(two.per_light.salu, 1.5, "three loop SALU over two lights");
    assert_eq!(one.per_light.salu, 3.0);
    assert_eq!(loops(&parse_dump(&body(2))[0]).len(), 1);
}

/// A kernel that loops over three light types in turn, each with one loop of four lights per
/// iteration after up to three lights shaded without a loop: one cost per type, in program
/// order, each loop divided by the lights it fetches (its loads, or its counter's step where
/// no load marks a light).
#[test]
fn a_kernel_with_a_loop_per_light_type_gives_one_cost_per_type() {
    use aco::typed_kernel_costs;
    // (light load, VALU per light) of the three types: scalar 32-byte loads, per-lane 16-byte
    // loads through a 4-byte index, and two scalar 16-byte loads (no load marks a light).
    let types: [(&[&str], usize); 3] = [
        (&["s_buffer_load_b256 s[16:23], s[12:15], 0x0"], 3),
        (&["buffer_load_b32 v9, v8, s[4:7], 0 offen", "buffer_load_b128 v[10:13], v9, s[8:11], 0 offen"], 5),
        (&["s_buffer_load_b128 s[24:27], s[12:15], 0x10", "s_buffer_load_b128 s[28:31], s[20:23], s9"], 2),
    ];
    let mut s = String::from(
        "ACO shader stage: SW (CS), HW (COMPUTE_SHADER)\ndisasm:\nBB0:\n\ts_load_b128 s[12:15], s[2:3], 0x0\n\tv_mov_b32 v0, 0\n",
    );
    let mut block = 1;
    let light = |s: &mut String, loads: &[&str], valu: usize| {
        for l in loads {
            s.push_str(&format!("\t{l}\n"));
        }
        s.push_str("\ts_waitcnt lgkmcnt(0)\n");
        for _ in 0..valu {
            s.push_str("\tv_fma_f32 v1, v2, v3, v1\n");
        }
    };
    for (loads, valu) in types {
        // The lights before the loop: set-up.
        s.push_str(&format!("BB{block}:\n"));
        for _ in 0..3 {
            light(&mut s, loads, valu);
        }
        block += 1;
        let header = block;
        s.push_str(&format!("BB{header}:\n\ts_cmp_ge_u32 s0, s1\n\ts_cbranch_scc1 BB{}\n", header + 1));
        for _ in 0..4 {
            light(&mut s, loads, valu);
        }
        s.push_str(&format!("\ts_add_u32 s0, s0, 4\n\ts_branch BB{header}\n"));
        block += 1;
    }
    s.push_str(&format!("BB{block}:\n\ts_endpgm\n\n*** SHADER STATS ***\nVGPRs: 8\n********************\n"));
    let shader = &parse_dump(&s)[0];
    assert_eq!(loops(shader).len(), 3);
    let costs = typed_kernel_costs(shader).expect("three loops");
    assert_eq!(costs.len(), 3);
    for (c, (_, valu)) in costs.iter().zip(types) {
        assert_eq!(c.lights_per_iteration, 4);
        assert_eq!(c.per_light.valu, valu as f64);
    }
    // The set-up is what no loop holds: the first block's instruction and the lights before
    // each loop.
    let before: usize = types.iter().map(|(_, valu)| 3 * valu).sum();
    assert_eq!(costs[0].setup.valu, (1 + before) as f64);
    // A kernel without a loop has no typed costs.
    let flat =
        "ACO shader stage: SW (CS), HW (COMPUTE_SHADER)\ndisasm:\nBB0:\n\tv_mov_b32 v0, 0\n\ts_endpgm\n";
    assert!(typed_kernel_costs(&parse_dump(flat)[0]).is_none());
}

#[test]
fn a_loop_counter_step_is_read_from_the_exit_test_register() {
    use aco::counter_step;
    let lines = |text: &str| text.lines().map(str::to_string).collect::<Vec<_>>();
    let grouped =
        lines("s_cmp_ge_u32 s14, s12\ns_add_u32 s1, s0, s14\ns_add_u32 s14, s14, 4\ns_branch BB135");
    assert_eq!(counter_step(&grouped), Some(4));
    let hex = lines("s_cmp_lt_u32 s3, s1\ns_addk_i32 s3, 0x10\ns_branch BB2");
    assert_eq!(counter_step(&hex), Some(16));
    // An add to a register the exit test does not compare is not the counter.
    let other = lines("s_cmp_ge_u32 s14, s12\ns_add_u32 s5, s5, 32\ns_branch BB1");
    assert_eq!(counter_step(&other), None);
}
