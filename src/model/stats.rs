//! Run figures gathered at the samples (docs/model.md section 7): peak load and pressure, contact
//! radius range, contact-path length, edge loading.

use crate::contact::ContactLaw;
#[cfg(doc)]
use crate::gait::host::HostInput;
use crate::gait::host::HELD_SHARE_FOR_SWING;
use crate::params::{InputSource, Params};
use crate::surface::{ContactSample, CupFrame};
use serde::{Deserialize, Serialize};

/// Share of the sliding path above which the head's swing across the contact normal is warned
/// of, 1: on a smooth gait it is below 0.6% (0.43% on the builtin cycle); three strides with
/// forces recorded at 1 kHz bring it to 22% with 1 N of noise (linear wear +6%) and 79% with
/// 5 N (2.3 times the wear), at 200 Hz with 15 N to 10% (+0.5%; docs/coupling.md, "The head's
/// swing in the cup").
pub const SWING_SHARE_WARNING: f64 = 0.05;

/// Share of the simulated time with the patch cut by the rim above which the swing warning
/// names the rim as a cause, 1.
pub const RIM_SHARE_FOR_SWING: f64 = 0.1;

/// Figures over the samples so far.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// Total weight of the samples: the simulated time covered, s.
    pub sampled_time: f64,
    /// Number of samples.
    pub samples: u64,
    /// Largest |F_f| (without gravity), N.
    pub peak_load: f64,
    /// Largest pressure on the liner: `(K/Gamma) delta` at the patch centre, or at the rim
    /// when the centre lies beyond it, Pa.
    pub peak_pressure: f64,
    /// Smallest contact radius over samples in contact, m (infinite before any contact).
    pub contact_radius_min: f64,
    /// Largest contact radius, m.
    pub contact_radius_max: f64,
    /// Contact-path length `sum |v_c| dt` over samples in contact, m.
    pub contact_path_length: f64,
    /// Largest `angle(n, p) + psi_max` over samples above the dislocation threshold, rad.
    pub rim_angle_max: f64,
    /// Whether the patch crossed the rim at a sample above the dislocation threshold.
    pub edge_loading: bool,
    /// Time spent in contact, s.
    pub contact_time: f64,
    /// Time with the patch cut by the rim at samples above the dislocation threshold, s.
    pub rim_time: f64,
    /// The head centre's path across the contact normal, `sum |v - (v.n) n| dt` over samples
    /// in contact, m: the head's swing in the cup, against [`RunStats::contact_path_length`].
    pub swing_path_length: f64,
}

impl Default for RunStats {
    fn default() -> Self {
        RunStats {
            sampled_time: 0.0,
            samples: 0,
            peak_load: 0.0,
            peak_pressure: 0.0,
            contact_radius_min: f64::INFINITY,
            contact_radius_max: 0.0,
            contact_path_length: 0.0,
            rim_angle_max: 0.0,
            edge_loading: false,
            contact_time: 0.0,
            rim_time: 0.0,
            swing_path_length: 0.0,
        }
    }
}

impl RunStats {
    /// The head's swing across the contact normal as a share of the sliding path,
    /// `swing_path_length / contact_path_length`, 1 (0 before any sliding).
    pub fn swing_share(&self) -> f64 {
        if self.contact_path_length > 0.0 {
            self.swing_path_length / self.contact_path_length
        } else {
            0.0
        }
    }

    /// The warning of a swing above [`SWING_SHARE_WARNING`] of the sliding path, naming the
    /// causes that `params` allow: the forces' high-frequency content where they come from a
    /// host or a file (the builtin cycle's are smooth), the rim where it cut the patch for more
    /// than [`RIM_SHARE_FOR_SWING`] of the time, and friction where `friction_coefficient` is
    /// above 0 (its force on the head moves it across the normal: 15% of the path at 0.1 on
    /// the builtin cycle). `held_share` is the share of a host's communication points with new
    /// forces but no force derivatives ([`HostInput::held_share`]): above
    /// [`HELD_SHARE_FOR_SWING`] the forces held over each step, which jump at every point, come
    /// first, with their remedy (9% of the path for FMPy's `simulate_fmu` on the builtin cycle
    /// at 1 ms, none with the derivatives). The wear and cross-shear then follow the swing as
    /// well as the gait.
    pub fn swing_warning(&self, params: &Params, held_share: Option<f64>) -> Option<String> {
        let share = self.swing_share();
        if share <= SWING_SHARE_WARNING {
            return None;
        }
        let rim = if self.sampled_time > 0.0 {
            self.rim_time / self.sampled_time
        } else {
            0.0
        };
        let forces = params.input_source != InputSource::BuiltinWalking;
        let held = forces && held_share.is_some_and(|h| h > HELD_SHARE_FOR_SWING);
        let mut causes = Vec::new();
        if held {
            causes.push(
                "the host's forces held over each communication step (set without their time derivatives, they \
                 jump at every communication point)"
                    .to_string(),
            );
        }
        if forces {
            causes.push(
                "high-frequency content of the forces (noise recorded above about 200 Hz, or the corners of \
                 noisy forces held linearly between communication points)"
                    .to_string(),
            );
        }
        // On a smooth gait a steep cup drives the swing too: 4.4% at 70/40 deg, the patch cut
        // all cycle, against 0.43% for the default cup.
        if rim > RIM_SHARE_FOR_SWING {
            causes.push(format!(
                "the rim (which cuts the patch over {:.0}% of the time)",
                100.0 * rim
            ));
        }
        if params.friction_coefficient > 0.0 {
            causes.push(format!(
                "friction (friction_coefficient {}, whose force on the head moves it across the normal)",
                params.friction_coefficient
            ));
        }
        if causes.is_empty() {
            causes.push("the head's own ringing on the liner".to_string());
        }
        let remedy = if held {
            "; give the FMU the inputs' time derivatives with each step (fmi2SetRealInputDerivatives: the \
             chords to the next point, or a spline's piece), and low-pass filter noisy forces, e.g. at 30 Hz \
             (docs/coupling.md, \"How a host should feed the FMU\")"
        } else if forces {
            "; low-pass filter the forces, e.g. at 30 Hz (the CLI's --lowpass-forces 30; docs/coupling.md, \
             \"The head's swing in the cup\")"
        } else {
            " (docs/coupling.md, \"The head's swing in the cup\")"
        };
        // What a swing costs where the forces drive it: a host's or a file's.
        let cost = if forces {
            " (noise at 10% of the path adds about 1% to the volume, at 20% about 10%)"
        } else {
            ""
        };
        Some(format!(
            "the head swings across the contact normal over {:.0}% of its sliding path (above {:.0}%), driven by \
             {}; the swing adds sliding and cross-shear{cost}{remedy}",
            100.0 * share,
            100.0 * SWING_SHARE_WARNING,
            causes.join(", or by ")
        ))
    }

    /// Adds one sample.
    pub fn add(&mut self, s: &ContactSample, law: &ContactLaw, cup: &CupFrame, force_threshold: f64) {
        self.sampled_time += s.weight;
        self.samples += 1;
        self.peak_load = self.peak_load.max(s.drive.norm());
        if s.penetration <= 0.0 {
            return;
        }
        self.contact_time += s.weight;
        let polar = cup.polar_angle(&s.normal);
        let peak = if polar > cup.opening_angle {
            // The centre is beyond the rim: the highest pressure on the liner is at the rim.
            law.pressure(s.penetration, polar - cup.opening_angle)
        } else {
            law.peak_pressure(s.penetration)
        };
        self.peak_pressure = self.peak_pressure.max(peak);
        let radius = law.contact_radius(s.penetration);
        self.contact_radius_min = self.contact_radius_min.min(radius);
        self.contact_radius_max = self.contact_radius_max.max(radius);
        self.contact_path_length += s.slip_velocity.norm() * s.weight;
        let across = s.velocity - s.normal * s.velocity.dot(&s.normal);
        self.swing_path_length += across.norm() * s.weight;
        if s.normal_force > force_threshold {
            let rim = polar + law.half_angle(s.penetration);
            self.rim_angle_max = self.rim_angle_max.max(rim);
            if rim > cup.opening_angle {
                self.edge_loading = true;
                self.rim_time += s.weight;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The warning starts above 5% of the sliding path, states the share, and names the causes
    /// the run allows: the forces only where they come from outside, the rim only where the
    /// patch was cut for more than a tenth of the time, friction only where there is some.
    #[test]
    fn the_swing_is_warned_of_above_5_percent_with_the_causes_the_run_allows() {
        let stats = |swing: f64, rim_time: f64| RunStats {
            sampled_time: 1.0,
            contact_path_length: 0.02,
            swing_path_length: swing * 0.02,
            rim_time,
            ..RunStats::default()
        };
        let host = Params {
            input_source: InputSource::Host,
            ..Params::default()
        };
        let builtin = Params {
            input_source: InputSource::BuiltinWalking,
            ..Params::default()
        };
        assert_eq!(stats(0.049, 0.0).swing_warning(&host, None), None);
        let plain = stats(0.2, 0.05).swing_warning(&host, None).expect("a swing of 20%");
        assert!(
            plain.contains("over 20% of its sliding path")
                && plain.contains("high-frequency content of the forces")
                && plain.contains("--lowpass-forces 30")
                && !plain.contains("rim")
                && !plain.contains("friction"),
            "{plain}"
        );
        let steep = stats(0.07, 0.9).swing_warning(&builtin, None).expect("a swing of 7%");
        assert!(
            steep.contains("the rim (which cuts the patch over 90% of the time)")
                && !steep.contains("forces")
                && !steep.contains("lowpass"),
            "{steep}"
        );
        let rubbing = Params {
            friction_coefficient: 0.1,
            ..builtin.clone()
        };
        let rubbed = stats(0.15, 0.0).swing_warning(&rubbing, None).expect("a swing of 15%");
        assert!(
            rubbed.contains("driven by friction (friction_coefficient 0.1,") && !rubbed.contains("forces"),
            "{rubbed}"
        );
        let held = stats(0.09, 0.0)
            .swing_warning(&host, Some(0.99))
            .expect("a swing of 9%");
        assert!(
            held.contains("driven by the host's forces held over each communication step")
                && held.contains("fmi2SetRealInputDerivatives")
                && held.contains("or by high-frequency content of the forces")
                && !held.contains("--lowpass-forces"),
            "{held}"
        );
        assert_eq!(
            stats(0.09, 0.0).swing_warning(&host, Some(0.3)),
            stats(0.09, 0.0).swing_warning(&host, None),
            "a host that mostly gives derivatives"
        );
        assert_eq!(
            stats(0.07, 0.9).swing_warning(&builtin, Some(1.0)),
            stats(0.07, 0.9).swing_warning(&builtin, None),
            "no host"
        );
        let alone = stats(0.06, 0.0).swing_warning(&builtin, None).expect("a swing of 6%");
        assert!(alone.contains("the head's own ringing on the liner"), "{alone}");
        assert_eq!(RunStats::default().swing_share(), 0.0);
    }
}
