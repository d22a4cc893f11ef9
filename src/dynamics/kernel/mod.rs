//! The time step: the per-node loop of Eq. 9 with Iwan friction (Eq. 7), the hook boundary
//! (Eq. 12), the oscillators' point forces (Eq. 13) and the WOB at the bit (Eq. 14). This is
//! where a run spends its time. Three parts, each in its file:
//!
//! - `step.rs`, stepping: one step of a `Simulation` (the ends, the tools, the recorder's and
//!   the audit's hooks);
//! - `coefficients.rs`, what is folded before the first step: per-node constants, the well's
//!   shape in blocks, the interior cut into runs of nodes that share their constants;
//! - `sweep.rs`, the nodes between the ends, written once over vectors of f64 lanes and
//!   specialised at compile time for the friction law, the window sums and the helix.
//!
//! The vectors, the choice of path and every `unsafe` live in `dynamics::simd`.

mod coefficients;
mod step;
mod sweep;

pub(super) use coefficients::NodeCoefficients;
pub(super) use step::MapInputs;

#[cfg(test)]
mod tests {
    use super::coefficients::{NodeRun, ShapeField, BLOCK};
    use crate::case::{paper_case, Case};
    use crate::dynamics::Simulation;
    use crate::dynamics::VectorPath;
    use crate::string::NodeBlocks;

    /// The check case whose sweep has runs of every length, split where the well walks.
    fn varied_case() -> Case {
        let c = crate::case::turning_survey_case();
        assert_eq!(crate::validate(&c), vec![]);
        c
    }

    #[test]
    fn runs_cover_the_interior_in_blocks_with_each_nodes_own_constants() {
        let c = varied_case();
        let sim = Simulation::new(&c);
        let (m, k) = (&sim.model, &sim.coefficients);
        let n = m.n_nodes();
        let mut next = 1;
        let mut lengths = Vec::new();
        for r in &k.runs {
            assert_eq!(r.start, next, "runs in order, without gaps");
            assert!(r.end > r.start);
            assert_eq!((r.start - 1) % BLOCK, 0, "runs start at a block");
            assert!(
                (r.end - 1) % BLOCK == 0 || r.end == n - 1,
                "runs end at a block or above the bit"
            );
            for i in r.start..r.end {
                let own = k.run_at(m, i, m.segment_stiffness_n_per_m[i]);
                let bits = |r: &NodeRun| {
                    [
                        r.stiffness_n_per_m,
                        r.keep,
                        r.gain,
                        r.spring_per_normal,
                        r.mu_dynamic,
                        r.mu_span,
                    ]
                    .map(f64::to_bits)
                };
                if r.uniform {
                    assert_eq!(bits(r), bits(&own), "node {i}");
                }
                // What a run without `uniform` reads per node is each node's own.
                assert_eq!(k.mu_span[i].to_bits(), own.mu_span.to_bits());
                assert!(r.walks || m.walk_factor[i] == 0.0, "node {i} walks");
            }
            lengths.push((r.end - r.start, r.uniform));
            next = r.end;
        }
        assert_eq!(next, n - 1, "the runs end above the bit");
        // The case has runs of several constants, blocks where sections meet, and nodes short
        // of a block above the bit.
        assert!(
            k.runs.iter().filter(|r| r.uniform).count() >= 4,
            "{lengths:?}"
        );
        assert!(k.runs.iter().any(|r| !r.uniform), "{lengths:?}");
        assert!(k.runs.iter().any(|r| r.walks) && k.runs.iter().any(|r| !r.walks));
        // The turning survey walks; the paper's well, in one plane, nowhere.
        assert!(m.walks);
        assert!(!Simulation::new(&paper_case()).model.walks);
        assert!((n - 2) % BLOCK != 0, "{n} nodes");
        // Node 1 of every array the sweep streams starts a line, and of the blocks.
        let node_1 = |a: &[f64]| a.as_ptr().wrapping_add(1) as usize % 64;
        for a in [&sim.displacement_m[..], &sim.velocity_m_s, &sim.friction_n] {
            assert_eq!(node_1(a), 0);
        }
        let block_1 = |b: &NodeBlocks| b.as_ptr().wrapping_add(NodeBlocks::offset(1)) as usize % 64;
        assert_eq!(block_1(&k.shape), 0);
        assert_eq!(block_1(&sim.recorder.window.nodes), 0);
        // The shape in its blocks is the model's.
        for i in 0..n {
            assert_eq!(
                k.shape.get(ShapeField::LATERAL_WEIGHT_N, i),
                m.lateral_weight_n[i]
            );
            assert_eq!(k.shape.get(ShapeField::BUILD, i), m.build_factor[i]);
            assert_eq!(k.shape.get(ShapeField::WALK, i), m.walk_factor[i]);
            assert_eq!(
                k.shape.get(ShapeField::STEADY_N, i),
                m.steady_axial_force_n(i)
            );
        }
    }

    #[test]
    fn every_path_gives_the_same_run_with_short_runs_and_walk() {
        let mut helix = varied_case();
        helix.friction.buckling_contact = true;
        for case in [varied_case(), helix] {
            let mut outputs = Vec::new();
            for path in VectorPath::ALL {
                let mut sim = Simulation::new(&case);
                if !sim.use_vector_path(path) {
                    continue;
                }
                let out = sim.run().expect("runs");
                outputs.push((path, serde_json::to_string(&out).unwrap()));
            }
            for (path, text) in &outputs[1..] {
                assert!(
                    *text == outputs[0].1,
                    "{} differs from {}",
                    path.name(),
                    outputs[0].0.name()
                );
            }
        }
    }

    /// √(x²) rounds back to |x| while x² is a normal number, which the contact force relies on
    /// where the well does not walk.
    #[test]
    fn the_root_of_a_square_is_the_magnitude() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..2_000_000 {
            let bits = next();
            // Exponents within ±500 of 1: x² stays normal.
            let exponent = 1023 - 500 + (bits >> 52) % 1000;
            let x =
                f64::from_bits((bits & ((1 << 52) - 1)) | (exponent << 52) | (bits & (1 << 63)));
            assert_eq!((x * x).sqrt().to_bits(), x.abs().to_bits(), "{x:e}");
        }
    }
}
