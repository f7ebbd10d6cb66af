//! The pendulum absorber (docs/model.md §2): a point mass on a rigid rod of length R pivoted on
//! its floor, with a rotational damper at the pivot; its DOF is the angle θ (rad).

use crate::error::Invalid;
use crate::lanes::Real;
use crate::model::device::{
    non_negative, positive, validate_common, Attachment, Coefficients, Device, Equations, Parameter, StrokeMeasure,
    COEFFICIENTS,
};
use crate::model::spec::{physical_key, DeviceKind, DeviceSpec, Keys, TuningTarget};
use crate::model::system::{StateRef, TangentWeights, Tuning};
use crate::numbers::show;

/// Longest pendulum accepted, m: beyond anything built (the largest building pendulums are a
/// few tens of metres); a longer one is a units slip or a detuned design.
pub const MAX_PENDULUM_LENGTH_M: f64 = 100.0;
/// Shortest pendulum accepted, m: shorter ones leave the mass matrix singular to working
/// precision (its angle term m R² vanishes beside the floor masses).
pub const MIN_PENDULUM_LENGTH_M: f64 = 1e-3;

/// A pendulum of `mass_kg` and `length_m` on `floor`, with a pivot damper of `damping_nms` (N·m·s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pendulum {
    /// Floor it hangs from, 1-based.
    pub floor: usize,
    /// Bob mass, kg.
    pub mass_kg: f64,
    /// Rod length R, m.
    pub length_m: f64,
    /// Rotational damping at the pivot, N·m·s.
    pub damping_nms: f64,
}

impl Pendulum {
    /// `(cos θ, sin θ)` as the equations in use see them: `(1, θ)` when linear.
    fn trig(at: &Attachment, theta: f64) -> (f64, f64) {
        if at.nonlinear() {
            let (si, co) = theta.sin_cos();
            (co, si)
        } else {
            (1.0, theta)
        }
    }
}

impl Device for Pendulum {
    fn kind(&self) -> &'static str {
        "pendulum"
    }
    fn floor(&self) -> usize {
        self.floor
    }
    fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    fn validate(&self, floors: usize) -> Result<(), Invalid> {
        validate_common(self.floor, self.mass_kg, floors)?;
        positive("pendulum length", self.length_m, "m")?;
        non_negative("pendulum damping", self.damping_nms, "N·m·s")?;
        if self.length_m < MIN_PENDULUM_LENGTH_M {
            return Err(format!(
                "pendulum length {} m is shorter than anything physical (limit {MIN_PENDULUM_LENGTH_M} m)",
                show(self.length_m)
            )
            .into());
        }
        if self.length_m > MAX_PENDULUM_LENGTH_M {
            return Err(format!(
                "pendulum length {} m is longer than anything physical (limit {MAX_PENDULUM_LENGTH_M} m)",
                show(self.length_m)
            )
            .into());
        }
        Ok(())
    }

    fn natural_frequency_rad_s(&self, g: f64) -> f64 {
        (g / self.length_m).sqrt()
    }

    fn damping_ratio(&self, g: f64) -> f64 {
        let w = self.natural_frequency_rad_s(g);
        self.damping_nms / (2.0 * self.mass_kg * w * self.length_m * self.length_m)
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter { name: "length_m", unit: "m", value: self.length_m },
            Parameter { name: "damping_nms", unit: "N·m·s", value: self.damping_nms },
        ]
    }

    fn stroke_measure(&self) -> StrokeMeasure {
        StrokeMeasure { key: "max_pendulum_angle_deg", angle: true, coordinate: "theta_rad" }
    }

    #[inline(always)]
    fn stroke<T: Real>(&self, at: &Attachment, q: &[T]) -> T {
        q[at.own]
    }

    fn response_warnings(&self, stroke: f64, _velocity: f64) -> Vec<String> {
        let deg = stroke.to_degrees();
        if deg > 180.0 {
            vec![format!("went over the top (max |theta| = {deg:.0} degrees): a real device would need stops, and the response is chaotic")]
        } else if deg > 90.0 {
            vec![format!("swung past 90 degrees (max |theta| = {deg:.0} degrees): a real device would need stops")]
        } else {
            Vec::new()
        }
    }

    fn damping_parameter(&self) -> usize {
        1
    }

    fn is_linear(&self, equations: Equations) -> bool {
        equations == Equations::Linear
    }

    /// `[m, m R, m R², m g R, c_d]`.
    fn coefficients(&self, at: &Attachment) -> Coefficients {
        let (m, l) = (self.mass_kg, self.length_m);
        [m, m * l, m * l * l, m * at.gravity_m_s2 * l, self.damping_nms]
    }

    #[inline(always)]
    fn add_terms<T: Real>(
        &self,
        c: &[T; COEFFICIENTS],
        at: &Attachment,
        s: StateRef<T>,
        a_g: T,
        r: Option<&mut [T]>,
        k: Option<(TangentWeights, &mut [T])>,
    ) {
        let [m, ml, mll, mgl, damping] = *c;
        let (d, f) = (at.own, at.floor);
        let nl = at.nonlinear();
        let (th, om, al) = (s.q[d], s.v[d], s.a[d]);
        let (co, si) = if nl {
            let (si, co) = th.sin_cos();
            (co, si)
        } else {
            (T::splat(1.0), th)
        };
        let floor_abs = s.a[f] + a_g;
        if let Some(r) = r {
            let centripetal = if nl { si * om * om } else { T::splat(0.0) };
            r[f] += m * floor_abs + ml * (co * al - centripetal);
            r[d] = ml * co * floor_abs + mll * al + damping * om + mgl * si;
        }
        if let Some((w, k)) = k {
            let (ws, wd, wm) = (T::splat(w.stiffness), T::splat(w.damping), T::splat(w.mass));
            // d/dθ of the floor row and of the restoring/coupling terms of the θ row.
            let (dfloor_dth, dth_dth, dfloor_dom) = if nl {
                (-ml * (si * al + co * om * om), -ml * si * floor_abs + mgl * co, T::splat(-2.0) * ml * si * om)
            } else {
                (T::splat(0.0), mgl, T::splat(0.0))
            };
            k[at.ff] += wm * m;
            k[at.fd] += wm * ml * co + ws * dfloor_dth + wd * dfloor_dom;
            k[at.df] += wm * ml * co;
            k[at.dd] += wm * mll + wd * damping + ws * dth_dth;
        }
    }

    fn add_influence(&self, at: &Attachment, q: &[f64], b: &mut [f64]) {
        b[at.floor] += self.mass_kg;
        b[at.own] = self.mass_kg * self.length_m * Self::trig(at, q[at.own]).0;
    }

    fn kinetic_energy(&self, at: &Attachment, q: &[f64], v: &[f64]) -> f64 {
        let (d, f, l) = (at.own, at.floor, self.length_m);
        let co = Self::trig(at, q[d]).0;
        0.5 * self.mass_kg * (v[f] * v[f] + 2.0 * l * co * v[f] * v[d] + l * l * v[d] * v[d])
    }

    fn potential_energy(&self, at: &Attachment, q: &[f64]) -> f64 {
        let th = q[at.own];
        let lift = if at.nonlinear() { 1.0 - th.cos() } else { 0.5 * th * th };
        self.mass_kg * at.gravity_m_s2 * self.length_m * lift
    }

    fn dissipation_power(&self, at: &Attachment, _q: &[f64], v: &[f64]) -> f64 {
        self.damping_nms * v[at.own] * v[at.own]
    }
}

/// A pendulum request: the manual length and damping, if given.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// (R, m; c_d1, N·m·s) under `tuning = "manual"`.
    manual: Option<(f64, f64)>,
}

impl DeviceSpec for Spec {
    type Device = Pendulum;

    fn linear_under(&self, equations: Equations) -> bool {
        equations == Equations::Linear
    }

    fn kind(&self) -> &'static str {
        "pendulum"
    }

    fn manual(&self, t: &TuningTarget) -> Pendulum {
        let (floor, mass_kg) = (t.floor, t.mass_kg);
        let (length_m, damping_nms) = self.manual.unwrap_or((1.0, 0.0));
        Pendulum { floor, mass_kg, length_m, damping_nms }
    }

    /// `R = g/ω_d²`, `c_d1 = 2ζ m ω_d R²` (docs/model.md §4).
    fn tuned(&self, t: &TuningTarget, tuning: Tuning) -> Pendulum {
        let w = tuning.frequency_ratio * t.omega_rad_s;
        let length_m = t.gravity_m_s2 / (w * w);
        let damping_nms = 2.0 * tuning.damping_ratio * t.mass_kg * w * length_m * length_m;
        Pendulum { floor: t.floor, mass_kg: t.mass_kg, length_m, damping_nms }
    }
}

/// The registry entry of `kind = "pendulum"`: keys `length_m`, `damping_nms` (manual).
pub struct Kind;

impl DeviceKind for Kind {
    type Spec = Spec;

    fn name(&self) -> &'static str {
        "pendulum"
    }

    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Spec, Invalid> {
        let length = physical_key(keys, "length_m", tuning, false)?;
        let damping = physical_key(keys, "damping_nms", tuning, true)?;
        Ok(Spec { manual: length.zip(damping) })
    }
}
