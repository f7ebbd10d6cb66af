//! The tuned liquid column damper (TLCD; Sakai et al. 1989): liquid of density ρ in a U-tube of
//! cross-section A, total length L and horizontal length B, with head-loss coefficient ξ; its
//! DOF is the liquid displacement u along the tube (m):
//! `ρAL ü + ½ ρA ξ |u̇| u̇ + 2ρAg u = −ρAB (ẍ_j + a_g)`, and the floor carries
//! `ρAL (ẍ_j + a_g) + ρAB ü` (docs/model.md §7). The linearised equations replace the head loss
//! by the harmonic equivalent `c_eq = 4 ρ A ξ V / (3π)` at the stated liquid velocity amplitude V.

use crate::error::Invalid;
use crate::lanes::Real;
use crate::model::device::{
    non_negative, positive, validate_common, within, Attachment, Coefficients, Device, Equations, Parameter,
    StrokeMeasure, COEFFICIENTS,
};
use crate::model::spec::{key_positive, physical_key, DeviceKind, DeviceSpec, Keys, TuningTarget};
use crate::model::system::{StateRef, TangentWeights, Tuning};
use crate::numbers::show;

/// Density used when `density_kg_m3` is not given: water, kg/m³.
pub const WATER_DENSITY_KG_M3: f64 = 1000.0;
/// Liquid velocity amplitude of the linearised head loss when not given, m/s.
pub const DEFAULT_LINEARISATION_VELOCITY_M_S: f64 = 0.1;
/// Largest ratio (either way) between the liquid's peak velocity in a run and the linearisation
/// velocity before a warning says the stated damping ratio does not hold (-).
pub const MAX_VELOCITY_MISMATCH: f64 = 2.0;
/// Shortest and longest liquid column accepted, m (as for the pendulum: beyond them a units
/// slip or a detuned design).
pub const LENGTH_RANGE_M: (f64, f64) = (1e-3, 100.0);
/// Range of the linearisation velocity accepted, m/s.
pub const VELOCITY_RANGE_M_S: (f64, f64) = (1e-4, 100.0);
/// Largest head-loss coefficient accepted (-): orifices give tens to hundreds.
pub const MAX_HEAD_LOSS: f64 = 1e4;

/// A liquid column damper on `floor`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiquidColumn {
    /// Floor it stands on, 1-based.
    pub floor: usize,
    /// Total liquid length L along the tube, m.
    pub length_m: f64,
    /// Horizontal length B, m (B < L).
    pub horizontal_length_m: f64,
    /// Cross-section A, m².
    pub area_m2: f64,
    /// Liquid density ρ, kg/m³.
    pub density_kg_m3: f64,
    /// Head-loss coefficient ξ, -.
    pub head_loss: f64,
    /// Liquid velocity amplitude V of the linearised head loss, m/s.
    pub linearisation_velocity_m_s: f64,
}

impl LiquidColumn {
    /// `ρ A`, kg/m.
    fn rho_a(&self) -> f64 {
        self.density_kg_m3 * self.area_m2
    }

    /// Equivalent linear damping `4 ρ A ξ V / (3π)`, N·s/m.
    pub fn equivalent_damping_ns_per_m(&self) -> f64 {
        4.0 * self.rho_a() * self.head_loss * self.linearisation_velocity_m_s / (3.0 * std::f64::consts::PI)
    }

    /// Damping coefficient and its derivative with respect to u̇ at liquid velocity `u_dot`:
    /// the head-loss force is `c(u̇) u̇`.
    fn damping(&self, at: &Attachment, u_dot: f64) -> (f64, f64) {
        if at.nonlinear() {
            let c = 0.5 * self.rho_a() * self.head_loss * u_dot.abs();
            (c, 2.0 * c)
        } else {
            let c = self.equivalent_damping_ns_per_m();
            (c, c)
        }
    }
}

impl Device for LiquidColumn {
    fn kind(&self) -> &'static str {
        "liquid-column"
    }
    fn floor(&self) -> usize {
        self.floor
    }
    fn mass_kg(&self) -> f64 {
        self.rho_a() * self.length_m
    }

    fn validate(&self, floors: usize) -> Result<(), Invalid> {
        validate_common(self.floor, self.mass_kg(), floors)?;
        positive("liquid column length", self.length_m, "m")?;
        positive("horizontal length", self.horizontal_length_m, "m")?;
        positive("column area", self.area_m2, "m²")?;
        positive("liquid density", self.density_kg_m3, "kg/m³")?;
        non_negative("head loss", self.head_loss, "-")?;
        positive("linearisation velocity", self.linearisation_velocity_m_s, "m/s")?;
        within("liquid column length", self.length_m, "m", LENGTH_RANGE_M)?;
        within("linearisation velocity", self.linearisation_velocity_m_s, "m/s", VELOCITY_RANGE_M_S)?;
        within("head loss", self.head_loss, "-", (0.0, MAX_HEAD_LOSS))?;
        let width = self.area_m2.sqrt();
        if width > self.horizontal_length_m {
            return Err(format!(
                "a column of cross-section {} m² is {} m wide, wider than its horizontal length {} m: not a U-tube (a lighter column, or a lower mode, gives a longer one)",
                show(crate::numbers::tidy(self.area_m2)),
                show(crate::numbers::tidy(width)),
                show(crate::numbers::tidy(self.horizontal_length_m))
            ).into());
        }
        if self.horizontal_length_m >= self.length_m {
            return Err(format!(
                "horizontal length {} m must be shorter than the liquid length {} m (the columns need liquid)",
                show(self.horizontal_length_m),
                show(self.length_m)
            )
            .into());
        }
        Ok(())
    }

    /// `√(2g / L)`.
    fn natural_frequency_rad_s(&self, g: f64) -> f64 {
        (2.0 * g / self.length_m).sqrt()
    }

    /// Of the linearised head loss: `c_eq / (2 ρ A L ω)`.
    fn damping_ratio(&self, g: f64) -> f64 {
        self.equivalent_damping_ns_per_m() / (2.0 * self.mass_kg() * self.natural_frequency_rad_s(g))
    }

    fn parameters(&self) -> Vec<Parameter> {
        vec![
            Parameter { name: "length_m", unit: "m", value: self.length_m },
            Parameter { name: "horizontal_length_m", unit: "m", value: self.horizontal_length_m },
            Parameter { name: "area_m2", unit: "m²", value: self.area_m2 },
            Parameter { name: "density_kg_m3", unit: "kg/m³", value: self.density_kg_m3 },
            Parameter { name: "head_loss", unit: "-", value: self.head_loss },
            Parameter { name: "linearisation_velocity_m_s", unit: "m/s", value: self.linearisation_velocity_m_s },
        ]
    }

    fn stroke_measure(&self) -> StrokeMeasure {
        StrokeMeasure { key: "max_liquid_displacement_m", angle: false, coordinate: "u_m" }
    }

    #[inline(always)]
    fn stroke<T: Real>(&self, at: &Attachment, q: &[T]) -> T {
        q[at.own]
    }

    /// The liquid leaves a vertical column once |u| passes `(L − B) / 2`.
    /// The liquid leaves a vertical column once |u| passes `(L − B) / 2`; and the damping the
    /// design states (ζ, from the head loss linearised at V) holds only if the liquid moves at
    /// about V.
    fn response_warnings(&self, stroke: f64, velocity: f64) -> Vec<String> {
        let tidy = |x: f64| format!("{x:.3}");
        let mut out = Vec::new();
        let limit = 0.5 * (self.length_m - self.horizontal_length_m);
        if stroke > limit {
            out.push(format!(
                "moved its liquid {} m, more than the {} m of a vertical column: the liquid would enter the horizontal tube and the model no longer holds",
                tidy(stroke),
                tidy(limit)
            ));
        }
        let v = self.linearisation_velocity_m_s;
        let ratio = velocity / v;
        if self.head_loss > 0.0 && !(1.0 / MAX_VELOCITY_MISMATCH..=MAX_VELOCITY_MISMATCH).contains(&ratio) {
            out.push(format!(
                "moved its liquid at up to {} m/s, far from the linearisation_velocity_m_s = {} its damping ratio and FRF assume: its real damping differs from the stated one (set linearisation_velocity_m_s near {})",
                tidy(velocity),
                tidy(v),
                tidy(velocity)
            ));
        }
        out
    }

    fn damping_parameter(&self) -> usize {
        4
    }

    fn is_linear(&self, equations: Equations) -> bool {
        equations == Equations::Linear || self.head_loss == 0.0
    }

    /// `[ρAL, ρAB, 2ρA g, ½ρAξ, c_eq]`.
    fn coefficients(&self, at: &Attachment) -> Coefficients {
        let rho_a = self.rho_a();
        [
            self.mass_kg(),
            rho_a * self.horizontal_length_m,
            2.0 * rho_a * at.gravity_m_s2,
            0.5 * rho_a * self.head_loss,
            self.equivalent_damping_ns_per_m(),
        ]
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
        let [ral, rab, restoring, head, linear] = *c;
        let (d, f) = (at.own, at.floor);
        // The head loss ½ρAξ|u̇|u̇ and its derivative, or the equivalent linear damping.
        let (damping, d_damping) = if at.nonlinear() {
            let c = head * s.v[d].abs();
            (c, T::splat(2.0) * c)
        } else {
            (linear, linear)
        };
        let floor_abs = s.a[f] + a_g;
        if let Some(r) = r {
            r[f] += ral * floor_abs + rab * s.a[d];
            r[d] = ral * s.a[d] + rab * floor_abs + damping * s.v[d] + restoring * s.q[d];
        }
        if let Some((w, k)) = k {
            let wm = T::splat(w.mass);
            k[at.ff] += wm * ral;
            k[at.fd] += wm * rab;
            k[at.df] += wm * rab;
            k[at.dd] += wm * ral + T::splat(w.damping) * d_damping + T::splat(w.stiffness) * restoring;
        }
    }

    fn add_influence(&self, at: &Attachment, _q: &[f64], b: &mut [f64]) {
        b[at.floor] += self.mass_kg();
        b[at.own] = self.rho_a() * self.horizontal_length_m;
    }

    fn kinetic_energy(&self, at: &Attachment, _q: &[f64], v: &[f64]) -> f64 {
        let (vf, vu) = (v[at.floor], v[at.own]);
        0.5 * self.mass_kg() * (vf * vf + vu * vu) + self.rho_a() * self.horizontal_length_m * vf * vu
    }

    fn potential_energy(&self, at: &Attachment, q: &[f64]) -> f64 {
        self.rho_a() * at.gravity_m_s2 * q[at.own] * q[at.own]
    }

    fn dissipation_power(&self, at: &Attachment, _q: &[f64], v: &[f64]) -> f64 {
        let vu = v[at.own];
        self.damping(at, vu).0 * vu * vu
    }
}

/// A liquid-column request: the manual geometry and head loss, or the shape of a tuned
/// column, with the liquid's density and the velocity its head loss is linearised at.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// (L, m; B, m; A, m²; ξ, -) under `tuning = "manual"`.
    manual: Option<(f64, f64, f64, f64)>,
    /// B / L of a tuned column (-).
    horizontal_ratio: f64,
    /// Liquid density, kg/m³.
    density_kg_m3: f64,
    /// Velocity amplitude of the linearised head loss, m/s.
    linearisation_velocity_m_s: f64,
}

impl Spec {
    fn column(
        &self,
        floor: usize,
        (length_m, horizontal_length_m, area_m2, head_loss): (f64, f64, f64, f64),
    ) -> LiquidColumn {
        LiquidColumn {
            floor,
            length_m,
            horizontal_length_m,
            area_m2,
            density_kg_m3: self.density_kg_m3,
            head_loss,
            linearisation_velocity_m_s: self.linearisation_velocity_m_s,
        }
    }
}

impl DeviceSpec for Spec {
    type Device = LiquidColumn;

    fn linear_under(&self, equations: Equations) -> bool {
        equations == Equations::Linear || self.manual.is_some_and(|m| m.3 == 0.0)
    }

    fn kind(&self) -> &'static str {
        "liquid-column"
    }

    fn own_mass_kg(&self) -> Option<f64> {
        self.manual.map(|(l, _, a, _)| self.density_kg_m3 * a * l)
    }

    fn manual(&self, t: &TuningTarget) -> LiquidColumn {
        self.column(t.floor, self.manual.unwrap_or((1.0, 0.5, 1.0, 0.0)))
    }

    /// `L = 2g / ω_d²`, `B = (B/L) L`, `A = m / (ρ L)`, and the head loss whose harmonic
    /// linearisation at V gives ζ: `ξ = 3π ζ L ω_d / (2V)`.
    fn tuned(&self, t: &TuningTarget, tuning: Tuning) -> LiquidColumn {
        let w = tuning.frequency_ratio * t.omega_rad_s;
        let l = 2.0 * t.gravity_m_s2 / (w * w);
        let area = t.mass_kg / (self.density_kg_m3 * l);
        let xi = 3.0 * std::f64::consts::PI * tuning.damping_ratio * l * w / (2.0 * self.linearisation_velocity_m_s);
        self.column(t.floor, (l, self.horizontal_ratio * l, area, xi))
    }

    /// The linearised column is exactly a tuned mass `α² m` (α = B/L) at the same frequency and
    /// damping ratio plus a rigid `(1 − α²) m` on the floor (docs/model.md §7): the rule is
    /// applied to that tuned mass on the primary made heavier by the rigid part, and its
    /// frequency ratio taken back to the bare mode's frequency.
    fn closed_form(&self, rule: &dyn Fn(f64) -> Tuning, mu: f64, _t: &TuningTarget) -> Tuning {
        let a2 = self.horizontal_ratio * self.horizontal_ratio;
        let heavier = 1.0 + (1.0 - a2) * mu;
        let t = rule(a2 * mu / heavier);
        Tuning { frequency_ratio: t.frequency_ratio / heavier.sqrt(), damping_ratio: t.damping_ratio }
    }
}

/// The registry entry of `kind = "liquid-column"`: keys `length_m`, `horizontal_length_m`,
/// `area_m2`, `head_loss` (manual) or `horizontal_ratio` (tuned), `density_kg_m3` (default
/// 1000) and `linearisation_velocity_m_s` (default 0.1).
pub struct Kind;

impl DeviceKind for Kind {
    type Spec = Spec;

    fn name(&self) -> &'static str {
        "liquid-column"
    }

    fn parse(&self, keys: &mut Keys, tuning: &str) -> Result<Spec, Invalid> {
        let length = physical_key(keys, "length_m", tuning, false)?;
        let horizontal = physical_key(keys, "horizontal_length_m", tuning, false)?;
        let area = physical_key(keys, "area_m2", tuning, false)?;
        let head_loss = physical_key(keys, "head_loss", tuning, true)?;
        let density_kg_m3 = keys.take("density_kg_m3").unwrap_or(WATER_DENSITY_KG_M3);
        key_positive("density_kg_m3", density_kg_m3)?;
        let linearisation_velocity_m_s =
            keys.take("linearisation_velocity_m_s").unwrap_or(DEFAULT_LINEARISATION_VELOCITY_M_S);
        key_positive("linearisation_velocity_m_s", linearisation_velocity_m_s)?;
        let manual = match (length, horizontal, area, head_loss) {
            (Some(l), Some(b), Some(a), Some(xi)) => Some((l, b, a, xi)),
            _ => None,
        };
        let horizontal_ratio = match (keys.take("horizontal_ratio"), manual) {
            (Some(_), Some(_)) => {
                return Err("horizontal_ratio is for a tuned column; a manual one gives horizontal_length_m".into())
            }
            (Some(r), None) if r > 0.0 && r < 1.0 => r,
            (Some(r), None) => {
                return Err(format!("horizontal_ratio = {} must be between 0 and 1 (B < L)", show(r)).into())
            }
            (None, Some((l, b, _, _))) => b / l,
            (None, None) => {
                return Err(format!(
                    "a liquid column tuned by tuning = \"{tuning}\" needs horizontal_ratio (B/L, between 0 and 1)"
                )
                .into())
            }
        };
        Ok(Spec { manual, horizontal_ratio, density_kg_m3, linearisation_velocity_m_s })
    }
}
