//! What a scenario asks the design for, one absorber at a time: its kind's request, floor,
//! target mode, mass and tuning rule (domain types; the scenario module only parses them).

use serde::Deserialize;

use crate::model::AnySpec;

/// How an absorber's frequency and damping are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TuningName {
    /// Den Hartog's fixed points on the equivalent single-mode system.
    FixedPoints,
    /// Physical values given in the scenario.
    Manual,
    /// Warburton (1982), harmonic base acceleration.
    WarburtonHarmonic,
    /// Warburton (1982), white-noise base acceleration.
    WarburtonWhiteNoise,
    /// Sadek et al. (1997), with the structural damping of the target mode.
    Sadek,
    /// Nishihara and Asami (2002), exact H∞.
    NishiharaAsami,
    /// The paper's GA on the paper's cost (Eq. 16), jointly over the absorbers that name it.
    Ga,
    /// The global optimum of the paper's cost, jointly over the absorbers that name it.
    Optimal,
    /// Minimum mean J1 over the scenario's records (time histories), jointly.
    MinJ1,
}

impl TuningName {
    /// The name as written in scenarios and outputs.
    pub fn label(self) -> &'static str {
        match self {
            Self::FixedPoints => "fixed-points",
            Self::Manual => "manual",
            Self::WarburtonHarmonic => "warburton-harmonic",
            Self::WarburtonWhiteNoise => "warburton-white-noise",
            Self::Sadek => "sadek",
            Self::NishiharaAsami => "nishihara-asami",
            Self::Ga => "ga",
            Self::Optimal => "optimal",
            Self::MinJ1 => "min-j1",
        }
    }
}

/// The methods `seismic design` compares by default (min-j1 runs time histories: opt in).
pub const DEFAULT_METHODS: [TuningName; 7] = [
    TuningName::FixedPoints,
    TuningName::WarburtonHarmonic,
    TuningName::WarburtonWhiteNoise,
    TuningName::Sadek,
    TuningName::NishiharaAsami,
    TuningName::Ga,
    TuningName::Optimal,
];

/// How an absorber's mass is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassSpec {
    /// As a ratio μ to the equivalent mass of the target mode at the absorber floor.
    Ratio(f64),
    /// Directly, kg.
    Kilograms(f64),
}

/// A validated absorber request: what to design, or what was given.
#[derive(Debug, Clone)]
pub struct AbsorberSpec {
    /// Position in the scenario's `[[absorbers]]` list, 1-based (for messages).
    pub index: usize,
    /// The kind's own request (its keys, validated).
    pub device: AnySpec,
    /// Floor, 1-based.
    pub floor: usize,
    /// Target mode, 1-based (None: the mode nearest the absorber's own frequency).
    pub mode: Option<usize>,
    /// Mass.
    pub mass: MassSpec,
    /// Tuning rule.
    pub tuning: TuningName,
}
