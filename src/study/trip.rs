//! Hook loads of a trip, from the soft-string statics: the string hanging from the hook with its
//! bit at some depth of the case's well, picked up, slacked off, rotated off bottom or slid on
//! bottom, with one friction factor in cased hole and another in open hole.
//!
//! This is the torque-and-drag model drilling engineers back friction out of: one friction
//! factor per hole type acting on the soft-string contact force (Johancsik), no static/dynamic
//! distinction. The broomstick chart and the friction calibration both stand on it.

use super::limit::at_depth;
use crate::case::Case;
use crate::statics::{self, Motion};
use crate::string::StringModel;
use serde::{Deserialize, Serialize};

/// What the rig was doing when a hook load was read.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[serde(rename_all = "snake_case")]
pub enum TripOperation {
    /// Tripping out (or picking up off bottom): friction acts down, the hook load is highest.
    PickUp,
    /// Tripping in off bottom: friction acts up.
    SlackOff,
    /// Rotating off bottom: no axial friction, the string's buoyed weight along the hole.
    Rotating,
    /// Sliding on bottom with the case's weight on bit, friction acting up.
    Sliding,
}

pub const ALL_OPERATIONS: [TripOperation; 4] = [
    TripOperation::PickUp,
    TripOperation::SlackOff,
    TripOperation::Rotating,
    TripOperation::Sliding,
];

impl TripOperation {
    pub fn key(self) -> &'static str {
        match self {
            TripOperation::PickUp => "pick_up",
            TripOperation::SlackOff => "slack_off",
            TripOperation::Rotating => "rotating",
            TripOperation::Sliding => "sliding",
        }
    }

    pub fn words(self) -> &'static str {
        match self {
            TripOperation::PickUp => "pick-up",
            TripOperation::SlackOff => "slack-off",
            TripOperation::Rotating => "rotating off bottom",
            TripOperation::Sliding => "sliding on bottom",
        }
    }

    /// Which way friction acts, and whether the bit is on bottom.
    fn motion(self) -> Motion {
        match self {
            TripOperation::PickUp => Motion::Up,
            TripOperation::SlackOff | TripOperation::Sliding => Motion::Down,
            TripOperation::Rotating => Motion::None,
        }
    }

    /// Whether friction enters the hook load at all (a rotating string's does not).
    pub fn has_friction(self) -> bool {
        self != TripOperation::Rotating
    }
}

/// Friction factors of the two hole types.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct FrictionFactors {
    pub cased: f64,
    pub open: f64,
}

/// The string with its bit at one depth, ready for any operation and friction.
pub struct StringAtDepth {
    pub bit_md_m: f64,
    model: StringModel,
    /// Whether each node lies in cased hole.
    cased: Vec<bool>,
    /// The case's weight on bit, for sliding on bottom.
    wob_n: f64,
}

impl StringAtDepth {
    /// The case's string with its bit at `bit_md_m`, its layout kept from the bit (BHA and
    /// tools come up with it; the top section is shortened). Expects a validated case and a
    /// depth within its well.
    pub fn new(case: &Case, bit_md_m: f64) -> StringAtDepth {
        let at = at_depth(case, bit_md_m);
        let model = StringModel::new(&at);
        let cased = model
            .md_m
            .iter()
            .map(|&md| crate::string::hole_section_at(&at, md).cased)
            .collect();
        StringAtDepth {
            bit_md_m,
            model,
            cased,
            wob_n: case.operation.wob.force_n(0.0),
        }
    }

    /// Whether any of the string lies in cased hole, and any in open hole.
    pub fn spans(&self) -> (bool, bool) {
        (
            self.cased.iter().any(|&c| c),
            self.cased.iter().any(|&c| !c),
        )
    }

    /// The hook load of `operation` with `factors` (without the block), or None where the
    /// string locks up (the compression runs away and there is no static state).
    pub fn hook_load_n(&self, operation: TripOperation, factors: FrictionFactors) -> Option<f64> {
        let mu: Vec<f64> = self
            .cased
            .iter()
            .map(|&c| if c { factors.cased } else { factors.open })
            .collect();
        self.hook_load_with(operation, &mu)
    }

    /// The same with the same factor everywhere (a mobilised friction coefficient).
    pub fn hook_load_uniform_n(&self, operation: TripOperation, mu: f64) -> Option<f64> {
        self.hook_load_with(operation, &vec![mu; self.cased.len()])
    }

    fn hook_load_with(&self, operation: TripOperation, mu: &[f64]) -> Option<f64> {
        let wob_n = if operation == TripOperation::Sliding {
            self.wob_n
        } else {
            0.0
        };
        let state = statics::solve(&self.model, wob_n, mu, operation.motion());
        state
            .locked_up_at_md_m
            .is_none()
            .then_some(state.hook_load_n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::paper_case;

    /// Pick-up above rotating above slack-off above sliding on bottom, at any friction; all
    /// four equal at zero friction but for the WOB.
    #[test]
    fn operations_order_as_friction_directs() {
        let case = paper_case();
        let s = StringAtDepth::new(&case, 2500.0);
        let f = FrictionFactors {
            cased: 0.2,
            open: 0.3,
        };
        let h = |op| s.hook_load_n(op, f).unwrap();
        assert!(h(TripOperation::PickUp) > h(TripOperation::Rotating));
        assert!(h(TripOperation::Rotating) > h(TripOperation::SlackOff));
        assert!(h(TripOperation::SlackOff) > h(TripOperation::Sliding));
        let zero = FrictionFactors {
            cased: 0.0,
            open: 0.0,
        };
        let rot = s.hook_load_n(TripOperation::Rotating, zero).unwrap();
        assert_eq!(s.hook_load_n(TripOperation::PickUp, zero).unwrap(), rot);
        let wob = case.operation.wob.force_n(0.0);
        let slide = s.hook_load_n(TripOperation::Sliding, zero).unwrap();
        assert!((rot - wob - slide).abs() < 1e-6 * rot.abs());
    }
}
