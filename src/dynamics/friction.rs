//! Friction coefficient against sliding speed, μ(v), between μ_s at rest and μ_d when sliding.

use super::simd::Lanes;
use crate::case::FrictionTransition;

/// A static-to-dynamic transition law. The solver is generic over it so that the time loop
/// carries no branch on the law. Every caller gives it μ_d and μ_s − μ_d (as
/// `kernel::NodeCoefficients` holds them), one node or a vector of them at a time: one code,
/// so the same bits.
pub trait TransitionLaw: Copy {
    /// μ at `speed_m_s` in every lane of a vector of nodes.
    fn mu_lanes<V: Lanes>(self, mu_dynamic: V, mu_span: V, speed_m_s: V) -> V;

    /// μ of one node.
    #[inline(always)]
    fn mu(self, mu_dynamic: f64, mu_span: f64, speed_m_s: f64) -> f64 {
        self.mu_lanes::<f64>(mu_dynamic, mu_span, speed_m_s)
    }
}

/// μ = μ_d + (μ_s − μ_d)(1 − |v|/v_c)² for |v| < v_c, μ_d above (docs/paper-case.md).
#[derive(Clone, Copy, Debug)]
pub struct Parabolic {
    pub inv_critical_velocity: f64,
}

impl TransitionLaw for Parabolic {
    #[inline(always)]
    fn mu_lanes<V: Lanes>(self, mu_dynamic: V, mu_span: V, speed_m_s: V) -> V {
        let x = speed_m_s.mul(V::splat(self.inv_critical_velocity));
        // 1 − x is positive for every x < 1 and +0 or negative from 1 on: the larger of it
        // and 0 is `mu`'s r.
        let r = V::splat(1.0).sub(x).max(V::splat(0.0));
        mu_dynamic.add(mu_span.mul(r).mul(r))
    }
}

/// Stribeck's exponential decay μ = μ_d + (μ_s − μ_d)·exp(−|v|/v_c).
#[derive(Clone, Copy, Debug)]
pub struct Exponential {
    pub inv_critical_velocity: f64,
}

impl TransitionLaw for Exponential {
    #[inline(always)]
    fn mu_lanes<V: Lanes>(self, mu_dynamic: V, mu_span: V, speed_m_s: V) -> V {
        // exp has no vector form that rounds as the scalar one does: lane by lane.
        let e = speed_m_s
            .neg()
            .mul(V::splat(self.inv_critical_velocity))
            .map(libm::exp);
        mu_dynamic.add(mu_span.mul(e))
    }
}

/// μ(v) for a case's transition, outside the time loop.
pub fn mu_at(transition: &FrictionTransition, mu_static: f64, mu_dynamic: f64, speed: f64) -> f64 {
    match *transition {
        FrictionTransition::Parabolic {
            critical_velocity_m_s,
        } => Parabolic {
            inv_critical_velocity: 1.0 / critical_velocity_m_s,
        }
        .mu(mu_dynamic, mu_static - mu_dynamic, speed),
        FrictionTransition::Exponential {
            critical_velocity_m_s,
        } => Exponential {
            inv_critical_velocity: 1.0 / critical_velocity_m_s,
        }
        .mu(mu_dynamic, mu_static - mu_dynamic, speed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabolic_runs_from_static_to_dynamic_and_stays() {
        let law = Parabolic {
            inv_critical_velocity: 1.0 / 0.05,
        };
        assert_eq!(law.mu(0.2, 0.25 - 0.2, 0.0), 0.25);
        assert!((law.mu(0.2, 0.25 - 0.2, 0.025) - (0.2 + 0.05 * 0.25)).abs() < 1e-15);
        assert_eq!(law.mu(0.2, 0.25 - 0.2, 0.05), 0.2);
        assert_eq!(law.mu(0.2, 0.25 - 0.2, 3.0), 0.2);
    }

    #[test]
    fn exponential_decays_by_e_at_critical_speed() {
        let law = Exponential {
            inv_critical_velocity: 1.0 / 0.05,
        };
        assert_eq!(law.mu(0.2, 0.25 - 0.2, 0.0), 0.25);
        let expected = 0.2 + 0.05 * (-1f64).exp();
        assert!((law.mu(0.2, 0.25 - 0.2, 0.05) - expected).abs() < 1e-15);
    }
}
