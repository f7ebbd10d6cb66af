//! The structural model: building plus absorbers, as residual and tangent (OpenSees-style:
//! the model knows nothing of the integrator that steps it).

mod building;
pub mod device;
pub mod devices;
mod floors;
mod linear;
mod mass;
pub mod packed;
pub mod spec;
pub mod storeys;
mod structure;
pub mod system;

pub use building::{
    chain_matrix, column_storey_stiffness, Building, Damping, GravityLoad, HysteresisModel, Modes,
    DEFAULT_COLLAPSE_DRIFT_RATIO,
};
pub use device::{Attachment, Device, Equations, Parameter, StrokeMeasure};
pub use devices::inerter::Inerter;
pub use devices::liquid_column::LiquidColumn;
pub use devices::pendulum::{Pendulum, MAX_PENDULUM_LENGTH_M};
pub use devices::spring_mass::SpringMass;
pub use devices::{Absorber, AnySpec};
pub use linear::LinearSystem;
pub use mass::FloorMass;
pub use packed::{Packed, MAX_PACKED_DOFS};
pub use spec::{DeviceSpec, TuningTarget};
pub use structure::Structure;
pub use system::{Energies, Model, StateRef, TangentWeights, Tuning, STANDARD_GRAVITY_M_S2};
