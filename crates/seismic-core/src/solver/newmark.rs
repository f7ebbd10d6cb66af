//! Newmark-β (docs/model.md §3): the average-acceleration rule by default, stepped by the
//! [transient driver](super::transient).

use super::analysis::{IntegrationStats, Recorder};
use super::excitation::Excitation;
use super::newton::NewtonSettings;
use super::rule::{
    constant_acceleration_predictor, newmark_kinematics, newmark_weights, AlphaFamily, IntegrationRule, StepState,
};
use super::transient::{self, DriverSettings};
use crate::failure::IntegrationError;
use crate::model::{Model, TangentWeights};

/// Newmark parameters and the driver settings of each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkSettings {
    /// γ (-), 1/2 for no numerical damping.
    pub gamma: f64,
    /// β (-), 1/4 for the constant average acceleration rule.
    pub beta: f64,
    /// Newton iteration settings.
    pub newton: NewtonSettings,
    /// How many times a failed step may be halved before the analysis fails.
    pub max_halvings: u32,
}

impl Default for NewmarkSettings {
    fn default() -> Self {
        Self { gamma: 0.5, beta: 0.25, newton: NewtonSettings::default(), max_halvings: 6 }
    }
}

impl NewmarkSettings {
    /// The driver part of these settings.
    pub fn driver(&self) -> DriverSettings {
        DriverSettings { newton: self.newton, max_halvings: self.max_halvings }
    }

    /// The rule as a member of the Newmark family (αm = αf = 0: the residual at the step's end),
    /// as the fixed-size path ([`super::lockstep`]) takes it.
    pub fn rule(&self) -> AlphaFamily {
        AlphaFamily { name: "newmark", beta: self.beta, gamma: self.gamma, alpha_m: 0.0, alpha_f: 0.0 }
    }
}

/// The Newmark-β rule (the residual at the step's end) with the driver settings it runs under.
#[derive(Debug, Clone)]
pub struct Newmark {
    settings: NewmarkSettings,
}

impl Newmark {
    /// The rule with the given settings.
    pub fn new(settings: NewmarkSettings) -> Self {
        Self { settings }
    }

    /// Steps `model` from rest through `excitation` with `substeps` analysis steps per
    /// interval, committing every analysis step to `recorder` (the driver with this rule).
    pub fn integrate<M: Model>(
        &self,
        model: &mut M,
        excitation: &(impl Excitation + ?Sized),
        substeps: usize,
        recorder: &mut impl Recorder,
    ) -> Result<IntegrationStats, IntegrationError> {
        transient::integrate(model, self, &self.settings.driver(), excitation, substeps, recorder)
    }
}

impl IntegrationRule for Newmark {
    fn name(&self) -> &'static str {
        "newmark"
    }

    #[inline]
    fn predict(&self, h: f64, st: &StepState, q1: &mut [f64]) {
        constant_acceleration_predictor(h, st, q1);
    }

    /// Newmark's kinematics; the residual is evaluated at the step's end.
    #[inline]
    fn trial(&self, h: f64, q1: &[f64], st: &mut StepState) -> bool {
        newmark_kinematics(self.settings.beta, self.settings.gamma, h, q1, st);
        false
    }

    /// `∂r/∂q + γ/(β h) ∂r/∂q̇ + 1/(β h²) ∂r/∂q̈`.
    #[inline]
    fn weights(&self, h: f64) -> TangentWeights {
        newmark_weights(self.settings.beta, self.settings.gamma, h)
    }

    #[inline]
    fn excitation_weight(&self) -> f64 {
        1.0
    }
}
