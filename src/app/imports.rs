//! What every job reads: the crate types they share (one import list, not one per file).

pub(super) use std::time::Instant;

pub(super) use nalgebra::DMatrix;
pub(super) use rayon::prelude::*;

pub(super) use std::collections::HashMap;
pub(super) use std::sync::Mutex;

pub(super) use crate::accuracy::{converge, Converged, StepControl};
pub(super) use crate::design::{Design, DesignedAbsorber, Designer, Tuning};
pub(super) use crate::design::{MassSpec, TuningName};
pub(super) use crate::error::{Error, Result};
pub(super) use crate::frf::FrequencyResponse;
pub(super) use crate::metrics::{
    performance, EnergyBalance, EnergyRecorder, History, Layout, Peaks, Performance, ResponseRecorder, StoreyLoops,
    StoreyRecorder, StoreyResponse,
};
pub(super) use crate::model::LinearSystem;
pub(super) use crate::model::{Absorber, Equations, Model, Structure};
pub(super) use crate::record::{parse_record, GroundMotion};
pub(super) use crate::scenario::in_scenario;
pub(super) use crate::scenario::{
    AnalysisSettings, IntegratorName, RecordSource, RecordSpec, Scenario, SpectralPeriod,
};
pub(super) use crate::solver::{dopri, exact, generalized_alpha, hht, transient, IntegrationStats, Newmark, Recorder};
