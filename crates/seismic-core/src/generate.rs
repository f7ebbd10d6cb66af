//! Random base excitation, generated instead of read (a shake-table drive, or earthquake-like
//! filtered noise): band-limited white noise, Kanai-Tajimi and Clough-Penzien spectra, with an
//! optional envelope. Each realisation is synthesised in the frequency domain — independent
//! Gaussian Fourier coefficients whose variance follows the target one-sided PSD G(f), then
//! one inverse real FFT (the realfft crate) — so the expected periodogram is the target at every
//! frequency bin. The generator is seeded (ChaCha8, one stream per realisation): the same seed
//! gives the same record on any thread count.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::record::{GroundMotion, RecordMeta, G_TO_M_S2};

/// The spectral shape of the noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Flat between `lo_hz` and `hi_hz`, zero outside.
    WhiteNoise {
        /// Lower band edge, Hz.
        lo_hz: f64,
        /// Upper band edge, Hz.
        hi_hz: f64,
    },
    /// Kanai-Tajimi: white bedrock noise through a ground filter of frequency `fg_hz` and damping `zeta_g`.
    KanaiTajimi {
        /// Ground frequency, Hz.
        fg_hz: f64,
        /// Ground damping ratio, -.
        zeta_g: f64,
    },
    /// Clough-Penzien: Kanai-Tajimi followed by a high-pass of frequency `ff_hz` and damping `zeta_f`.
    CloughPenzien {
        /// Ground frequency, Hz.
        fg_hz: f64,
        /// Ground damping ratio, -.
        zeta_g: f64,
        /// High-pass frequency, Hz.
        ff_hz: f64,
        /// High-pass damping ratio, -.
        zeta_f: f64,
    },
}

/// How strong the noise is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Intensity {
    /// The expected RMS of the (stationary) signal, m/s².
    Rms(f64),
    /// The two-sided PSD S0 of the bedrock white noise (Kanai-Tajimi, Clough-Penzien), m²/s³
    /// per rad/s: G(f) = 4π S0 · shape(f).
    S0(f64),
    /// Each realisation scaled to this peak, g.
    PgaG(f64),
}

/// A time envelope multiplying the stationary noise (peak 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Envelope {
    /// None: stationary.
    None,
    /// Linear rise over `rise_s`, flat for `hold_s`, linear decay to zero at the end.
    Trapezoid {
        /// Rise time, s.
        rise_s: f64,
        /// Time at full strength, s.
        hold_s: f64,
    },
    /// Saragoni and Hart (1974) in Boore's (2003) form, ε = 0.2, η = 0.05 over the duration.
    SaragoniHart,
}

/// A generated record: shape, intensity, envelope, length, step and seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Generator {
    /// Spectral shape.
    pub shape: Shape,
    /// Intensity.
    pub intensity: Intensity,
    /// Envelope.
    pub envelope: Envelope,
    /// Duration, s.
    pub duration_s: f64,
    /// Sample step, s.
    pub dt_s: f64,
    /// Seed.
    pub seed: u64,
}

impl Shape {
    /// The kind as written in scenarios, with its parameters: `white-noise 0.5-20 Hz`.
    pub fn label(&self) -> String {
        match *self {
            Shape::WhiteNoise { lo_hz, hi_hz } => format!("white-noise {lo_hz}-{hi_hz} Hz"),
            Shape::KanaiTajimi { fg_hz, zeta_g } => format!("kanai-tajimi fg = {fg_hz} Hz, zeta_g = {zeta_g}"),
            Shape::CloughPenzien { fg_hz, zeta_g, ff_hz, zeta_f } => {
                format!("clough-penzien fg = {fg_hz} Hz, zeta_g = {zeta_g}, ff = {ff_hz} Hz, zeta_f = {zeta_f}")
            }
        }
    }
}

impl Generator {
    /// Samples in a realisation.
    pub fn samples(&self) -> usize {
        (self.duration_s / self.dt_s).round() as usize + 1
    }

    /// The shape alone at `f_hz` (1 at the flat part of white noise, at f → 0 of Kanai-Tajimi).
    fn shape_at(&self, f_hz: f64) -> f64 {
        let filter = |f: f64, fc: f64, z: f64| {
            let r = f / fc;
            (1.0 + 4.0 * z * z * r * r) / ((1.0 - r * r).powi(2) + 4.0 * z * z * r * r)
        };
        match self.shape {
            Shape::WhiteNoise { lo_hz, hi_hz } => f64::from(u8::from((lo_hz..=hi_hz).contains(&f_hz))),
            Shape::KanaiTajimi { fg_hz, zeta_g } => filter(f_hz, fg_hz, zeta_g),
            Shape::CloughPenzien { fg_hz, zeta_g, ff_hz, zeta_f } => {
                let r = f_hz / ff_hz;
                let high_pass = r.powi(4) / ((1.0 - r * r).powi(2) + 4.0 * zeta_f * zeta_f * r * r);
                filter(f_hz, fg_hz, zeta_g) * high_pass
            }
        }
    }

    /// The frequency bins a realisation is synthesised on: spacing Δf = 1/(N dt), from Δf to
    /// below the Nyquist frequency (the mean and the Nyquist bin carry nothing).
    fn bins(&self) -> (usize, f64) {
        let n = self.samples();
        ((n - 1) / 2, 1.0 / (n as f64 * self.dt_s))
    }

    /// The factor from the shape to the one-sided PSD: 4π S0, or for `Rms` whatever makes
    /// Σ G(f_k) Δf over the synthesised bins rms² (so each realisation's expected mean square is
    /// exactly rms², however narrow or peaked the spectrum).
    fn scale(&self) -> f64 {
        match self.intensity {
            Intensity::S0(s0) => 4.0 * std::f64::consts::PI * s0,
            Intensity::PgaG(_) => 4.0 * std::f64::consts::PI,
            Intensity::Rms(rms) => {
                let (count, df) = self.bins();
                let area: f64 = (1..=count).map(|k| self.shape_at(k as f64 * df) * df).sum();
                rms * rms / area
            }
        }
    }

    /// The target one-sided PSD of the stationary noise (before the envelope) at `f_hz`,
    /// (m/s²)²/Hz; for `PgaG`, of unit S0 (the realisations are rescaled afterwards).
    pub fn psd(&self, f_hz: f64) -> f64 {
        self.scale() * self.shape_at(f_hz)
    }

    /// The power the synthesised bins carry relative to the shape's: zero when no bin lies in
    /// the spectrum (a band narrower than 1/duration).
    pub fn bins_with_power(&self) -> usize {
        let (count, df) = self.bins();
        (1..=count).filter(|&k| self.shape_at(k as f64 * df) > 0.0).count()
    }

    /// The envelope at `t_s`.
    fn envelope_at(&self, t_s: f64) -> f64 {
        let d = self.duration_s;
        match self.envelope {
            Envelope::None => 1.0,
            Envelope::Trapezoid { rise_s, hold_s } => {
                if t_s < rise_s {
                    t_s / rise_s
                } else if t_s <= rise_s + hold_s {
                    1.0
                } else {
                    ((d - t_s) / (d - rise_s - hold_s).max(f64::MIN_POSITIVE)).max(0.0)
                }
            }
            Envelope::SaragoniHart => {
                let (eps, eta): (f64, f64) = (0.2, 0.05);
                let b = -eps * eta.ln() / (1.0 + eps * (eps.ln() - 1.0));
                let c = b / eps;
                let a = (std::f64::consts::E / eps).powf(b);
                let x = t_s / d;
                a * x.powf(b) * (-c * x).exp()
            }
        }
    }

    /// Realisation `k` (from 0) as a record named `name`.
    pub fn realisation(&self, name: &str, k: u64) -> crate::error::Result<GroundMotion> {
        let n = self.samples();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k);
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let inverse = planner.plan_fft_inverse(n);
        let mut spectrum = inverse.make_input_vec();
        let df = 1.0 / (n as f64 * self.dt_s);
        let last = spectrum.len() - 1;
        let scale = self.scale();
        for (bin, x) in spectrum.iter_mut().enumerate() {
            // Independent Gaussian coefficients, E|X_k|² = G(f_k) Δf / 2 (the inverse FFT is not
            // normalised; the conjugate half doubles the power): E[x²] = Σ G Δf.
            let (re, im): (f64, f64) = (StandardNormal.sample(&mut rng), StandardNormal.sample(&mut rng));
            let edge = bin == 0 || (bin == last && n.is_multiple_of(2));
            let sigma = if edge { 0.0 } else { (scale * self.shape_at(bin as f64 * df) * df / 4.0).sqrt() };
            *x = realfft::num_complex::Complex::new(sigma * re, sigma * im);
        }
        let mut samples = inverse.make_output_vec();
        inverse.process(&mut spectrum, &mut samples).map_err(|e| crate::error::Error::Record {
            source_name: name.to_string(),
            message: format!("cannot synthesise the noise: {e}"),
        })?;
        for (i, s) in samples.iter_mut().enumerate() {
            *s *= self.envelope_at(i as f64 * self.dt_s);
        }
        if let Intensity::PgaG(pga) = self.intensity {
            let peak = samples.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            samples.iter_mut().for_each(|s| *s *= pga * G_TO_M_S2 / peak);
        }
        let meta = RecordMeta {
            format: "generated".into(),
            component: Some(format!("realisation {}", k + 1)),
            units: "m/s2".into(),
            ..RecordMeta::default()
        };
        Ok(GroundMotion::new(name, self.dt_s, samples)?.with_meta(meta))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gen(shape: Shape, envelope: Envelope) -> Generator {
        Generator { shape, intensity: Intensity::S0(1.0), envelope, duration_s: 20.0, dt_s: 0.01, seed: 3 }
    }

    #[test]
    fn the_envelopes_have_their_published_shapes() {
        let w = Shape::WhiteNoise { lo_hz: 0.5, hi_hz: 20.0 };
        // Saragoni-Hart (Boore 2003): peak 1 at ε = 0.2 of the duration, η = 0.05 of it at the end.
        let sh = gen(w, Envelope::SaragoniHart);
        assert!((sh.envelope_at(4.0) - 1.0).abs() < 1e-12);
        assert!(sh.envelope_at(3.9) < 1.0 && sh.envelope_at(4.1) < 1.0);
        assert!((sh.envelope_at(20.0) - 0.05).abs() < 1e-12);
        let tr = gen(w, Envelope::Trapezoid { rise_s: 2.0, hold_s: 8.0 });
        assert_eq!(
            [tr.envelope_at(1.0), tr.envelope_at(5.0), tr.envelope_at(15.0), tr.envelope_at(20.0)],
            [0.5, 1.0, 0.5, 0.0]
        );
    }

    #[test]
    fn the_spectral_shapes_are_the_closed_forms() {
        let (fg, zg, ff, zf) = (2.5, 0.6, 0.25, 0.6);
        let kt = gen(Shape::KanaiTajimi { fg_hz: fg, zeta_g: zg }, Envelope::None);
        let cp = gen(Shape::CloughPenzien { fg_hz: fg, zeta_g: zg, ff_hz: ff, zeta_f: zf }, Envelope::None);
        // Kanai-Tajimi at its ground frequency: (1 + 4ζ²)/(4ζ²), times 4π S0.
        let at_fg = 4.0 * std::f64::consts::PI * (1.0 + 4.0 * zg * zg) / (4.0 * zg * zg);
        assert!((kt.psd(fg) / at_fg - 1.0).abs() < 1e-12);
        // Clough-Penzien: Kanai-Tajimi times the high-pass r⁴ / ((1 − r²)² + 4ζ_f² r²), r = f/f_f.
        for f in [0.01, 0.25, 1.0, 20.0] {
            let r: f64 = f / ff;
            let high_pass = r.powi(4) / ((1.0 - r * r).powi(2) + 4.0 * zf * zf * r * r);
            assert!((cp.psd(f) / (kt.psd(f) * high_pass) - 1.0).abs() < 1e-12, "{f}");
        }
        assert!(cp.psd(0.01) < 1e-5 * kt.psd(0.01) && (cp.psd(20.0) / kt.psd(20.0) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn a_pga_target_is_met_exactly() {
        let mut g = gen(Shape::WhiteNoise { lo_hz: 0.5, hi_hz: 20.0 }, Envelope::SaragoniHart);
        g.intensity = Intensity::PgaG(0.3);
        let r = g.realisation("x", 0).unwrap();
        assert!((r.pga_m_s2() - 0.3 * G_TO_M_S2).abs() < 1e-12);
    }
}
