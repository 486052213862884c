//! What part of a recorded trial to run, and as how many strides: the time window a user asks
//! for, the whole strides inside it (heel strikes of [`super::strides`]), and the checks that
//! stop a run on input that cannot be right (docs/studies.md, "Running a raw trial").

use super::strides::strikes;
use super::tabulated::{millisecond_times, TabulatedGait};

/// A time window asked for, `(from, to)` in s of the trial's own time; `None` ends take the
/// data's.
pub type TimeWindow = (Option<f64>, Option<f64>);

/// How many strides a span holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StrideChoice {
    /// Found from the heel strikes: the whole strides inside the window.
    Auto,
    /// The window is this many strides of equal duration (1: the window is one cycle).
    Count(usize),
}

/// What to run of a trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Start and end of the run, s.
    pub run: (f64, f64),
    /// Start and end of each stride of the run, s.
    pub strides: Vec<(f64, f64)>,
    /// Mean duration of a stride (the cycle period the annual figures use), s.
    pub cycle_period: f64,
    /// Sentences on what was left out (partial strides at the ends of the window).
    pub notes: Vec<String>,
    /// Sentences on what is implausible but was run.
    pub warnings: Vec<String>,
}

/// Closure mismatch above which a span without a detected stride is not taken as one, 1 (the
/// largest jump between the span's first and last sample, as a share of a signal's range).
pub const CLOSED_SPAN_MISMATCH: f64 = 0.05;
/// Smallest plausible peak hip load, in body weights: below it the columns are not the hip
/// force (moments, another joint, wrong units); walking peaks at 2.5 to 5.
pub const PEAK_LOAD_MIN_BW: f64 = 0.5;
/// Smallest plausible flexion range of a stride, rad (1 deg): below it the angles were scaled
/// as degrees though they are radians; walking flexes the hip 40 to 50 deg.
pub const FLEXION_RANGE_MIN: f64 = std::f64::consts::PI / 180.0;

/// The strides of `window` (s, inside the gait's data) as `choice` asks.
pub fn plan(gait: &TabulatedGait, window: (f64, f64), choice: StrideChoice) -> Plan {
    let (w0, w1) = window;
    let even = |n: usize| {
        let d = (w1 - w0) / n as f64;
        Plan {
            run: window,
            strides: (0..n)
                .map(|k| (w0 + k as f64 * d, if k + 1 == n { w1 } else { w0 + (k + 1) as f64 * d }))
                .collect(),
            cycle_period: d,
            notes: Vec::new(),
            warnings: Vec::new(),
        }
    };
    if let StrideChoice::Count(n) = choice {
        return even(n.max(1));
    }
    let found = strikes(gait);
    let whole = found.whole_strides(w0 - 1e-9, w1 + 1e-9);
    if let (Some(first), Some(last)) = (whole.first(), whole.last()) {
        let run = (first.0, last.1);
        let mut notes = Vec::new();
        let mut left = Vec::new();
        if run.0 - w0 > 1e-3 {
            left.push(format!("{w0:.3} to {:.3} s", run.0));
        }
        if w1 - run.1 > 1e-3 {
            left.push(format!("{:.3} to {w1:.3} s", run.1));
        }
        if !left.is_empty() {
            notes.push(format!(
                "{} whole stride{} from {:.3} to {:.3} s {} run; the partial strides at the ends ({}) are left out",
                whole.len(),
                if whole.len() == 1 { "" } else { "s" },
                run.0,
                run.1,
                if whole.len() == 1 { "is" } else { "are" },
                left.join(" and ")
            ));
        }
        return Plan {
            run,
            cycle_period: (run.1 - run.0) / whole.len() as f64,
            strides: whole,
            notes,
            warnings: Vec::new(),
        };
    }
    let mut windowed = gait.clone();
    windowed.span = window;
    let mut one = even(1);
    if windowed.closure_mismatch() > CLOSED_SPAN_MISMATCH {
        let stride = match found.stride_time() {
            Some(t) => format!("the trial's stride time is {t:.3} s"),
            None => "no stride was detected in the trial".to_string(),
        };
        one.warnings.push(format!(
            "the span {w0:.3} to {w1:.3} s ({:.3} s) holds less than one detectable stride ({stride}); it is run as one cycle, so the annual figures take it for a whole stride (give a window of whole strides, or `--strides 1` if it is one)",
            w1 - w0
        ));
    }
    one
}

/// Samples of `f` every millisecond over `(a, b)`, s.
fn sampled(a: f64, b: f64, f: impl Fn(f64) -> f64) -> impl Iterator<Item = f64> {
    millisecond_times(a, b).map(f)
}

/// An error when the hip load over `run` (s) peaks below [`PEAK_LOAD_MIN_BW`] body weights
/// (`body_weight`, N); `label` names the files.
pub fn check_peak_load(gait: &TabulatedGait, run: (f64, f64), body_weight: f64, label: &str) -> Result<(), String> {
    let peak = sampled(run.0, run.1, |t| gait.load_magnitude(t)).fold(0.0, f64::max);
    if peak < PEAK_LOAD_MIN_BW * body_weight {
        return Err(format!(
            "{label}: the hip load peaks at {peak:.1} N from {:.3} to {:.3} s, {:.2} body weights (walking peaks at 2.5 to 5): the force columns look like moments, another joint's or in other units",
            run.0,
            run.1,
            peak / body_weight
        ));
    }
    Ok(())
}

/// Frequency above which walking's hip angles carry almost nothing, Hz: the angle-noise
/// check looks at the angles' content above it.
pub const ANGLE_NOISE_CUTOFF: f64 = 12.0;

/// Content of the hip angles above [`ANGLE_NOISE_CUTOFF`] that is warned of, rad (0.02 deg;
/// the builtin cycle sampled at 200 Hz has 0.006 deg): noise in the motion slides the head
/// back and forth across its path. Two strides of the builtin cycle as an OpenSim motion at
/// 100 Hz with Gaussian noise on the three hip angles give, against the noise-free motion,
/// +1.2% linear wear and +4% cross-shear at 0.03 deg, +12% and +41% at 0.1 deg, and +72% and
/// +207% at 0.3 deg (`python3 scripts/angle_noise.py`; docs/studies.md, "Noise in the motion").
pub const ANGLE_NOISE_WARNING: f64 = 0.02 * std::f64::consts::PI / 180.0;

/// The warning of hip angles whose content above [`ANGLE_NOISE_CUTOFF`] passes
/// [`ANGLE_NOISE_WARNING`], if they do (`None` also where the samples are too sparse or uneven
/// to tell).
pub fn check_angle_noise(gait: &TabulatedGait, label: &str) -> Option<String> {
    let noise = gait.angle_content_above(ANGLE_NOISE_CUTOFF)?;
    (noise > ANGLE_NOISE_WARNING).then(|| {
        format!(
            "{label}: the hip angles carry {:.3} deg RMS above {ANGLE_NOISE_CUTOFF} Hz, where walking has almost nothing: noise in the motion slides the head back and forth, which adds to the wear and the cross-shear (noise of 0.03 deg: about +1% linear wear; 0.1 deg: +12%, cross-shear +41%); low-pass filter the angles, e.g. at 6 Hz (the CLI's --lowpass-angles 6; docs/studies.md, \"Noise in the motion\")",
            noise * 180.0 / std::f64::consts::PI
        )
    })
}

/// The flexion of each stride (s) against [`FLEXION_RANGE_MIN`]: an error when every stride
/// is under it (no walking trial is; this is radians read as degrees), else a warning naming
/// the first stride under it, if any.
pub fn check_flexion(gait: &TabulatedGait, strides: &[(f64, f64)], label: &str) -> Result<Vec<String>, String> {
    let flat: Vec<((f64, f64), f64)> = strides
        .iter()
        .map(|&(a, b)| {
            let (lo, hi) =
                sampled(a, b, |t| gait.angles[0].value(t)).fold((f64::MAX, f64::MIN), |r, v| (r.0.min(v), r.1.max(v)));
            ((a, b), hi - lo)
        })
        .filter(|(_, range)| *range < FLEXION_RANGE_MIN)
        .collect();
    let Some(&((a, b), range)) = flat.first() else {
        return Ok(Vec::new());
    };
    let sentence = format!(
        "{label}: the hip flexion moves only {:.2} deg in the stride from {a:.3} to {b:.3} s (walking: 40 to 50 deg): the angles look like radians read as degrees",
        range.to_degrees()
    );
    if flat.len() == strides.len() {
        Err(format!(
            "{sentence}; every stride of the run is as still, so it is not run"
        ))
    } else {
        Ok(vec![sentence])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::builtin::{BuiltinWalking, WALKING_PERIOD};
    use crate::gait::spline::Spline;
    use crate::gait::{GaitSignal, LoadSpec};
    use crate::params::{LoadConvention, LoadFrame, Side};

    /// The builtin cycle tabulated at 5 ms from `from` to `to`, s.
    fn builtin_trial(from: f64, to: f64) -> TabulatedGait {
        let walk = BuiltinWalking {
            body_weight: 800.0,
            side: Side::Right,
        };
        let n = ((to - from) / 5e-3).round() as usize;
        let t: Vec<f64> = (0..=n).map(|k| from + (to - from) * k as f64 / n as f64).collect();
        let samples: Vec<_> = t.iter().map(|&t| walk.sample(t)).collect();
        let spline = |f: &dyn Fn(&crate::gait::GaitSample) -> f64| {
            Spline::not_a_knot(&t, &samples.iter().map(f).collect::<Vec<_>>())
        };
        TabulatedGait {
            forces: [spline(&|s| s.load.x), spline(&|s| s.load.y), spline(&|s| s.load.z)],
            angles: [
                spline(&|s| s.angles[0]),
                spline(&|s| s.angles[1]),
                spline(&|s| s.angles[2]),
            ],
            spec: LoadSpec {
                convention: LoadConvention::Drive,
                frame: LoadFrame::Pelvis,
            },
            span: (from, to),
            period: None,
        }
    }

    #[test]
    fn noise_on_the_hip_angles_is_warned_of_and_walking_is_not() {
        // The builtin cycle sampled at 200 Hz: walking's own content above 12 Hz.
        let clean = builtin_trial(0.0, 2.0 * WALKING_PERIOD);
        let own = clean.angle_content_above(ANGLE_NOISE_CUTOFF).expect("evenly spaced");
        assert!(own < 0.5 * ANGLE_NOISE_WARNING, "walking's own content {own:e} rad");
        assert_eq!(check_angle_noise(&clean, "ik.mot"), None);
        // Alternating +-0.1 deg on every sample: all of it at the Nyquist rate, above the cutoff.
        let mut noisy = clean.clone();
        let step = 0.1f64.to_radians();
        for spline in &mut noisy.angles {
            let values: Vec<f64> = spline
                .knot_values()
                .iter()
                .enumerate()
                .map(|(k, v)| v + if k % 2 == 0 { step } else { -step })
                .collect();
            *spline = Spline::not_a_knot(spline.knots(), &values);
        }
        let content = noisy.angle_content_above(ANGLE_NOISE_CUTOFF).unwrap();
        assert!((content - step).abs() < 0.05 * step, "{content:e} against {step:e}");
        let warning = check_angle_noise(&noisy, "ik.mot").expect("noise of 0.1 deg");
        assert!(warning.starts_with("ik.mot: the hip angles carry 0.1"), "{warning}");
        // Samples too sparse to tell noise from motion: no check.
        let sparse = TabulatedGait {
            angles: clean.angles.clone().map(|s| {
                let knots: Vec<f64> = s.knots().iter().step_by(8).copied().collect();
                let values: Vec<f64> = knots.iter().map(|&t| s.value(t)).collect();
                Spline::not_a_knot(&knots, &values)
            }),
            ..clean.clone()
        };
        assert_eq!(sparse.angle_content_above(ANGLE_NOISE_CUTOFF), None);
    }

    #[test]
    fn whole_strides_are_run_and_partial_ones_left_out() {
        let gait = builtin_trial(-0.55, 3.0 * WALKING_PERIOD + 0.55);
        let plan = plan(&gait, gait.span, StrideChoice::Auto);
        assert_eq!(plan.strides.len(), 3, "{plan:?}");
        assert!((plan.cycle_period - WALKING_PERIOD).abs() < 1e-4, "{plan:?}");
        assert!(plan.notes[0].contains("partial strides"), "{:?}", plan.notes);
        assert!(plan.warnings.is_empty());
    }

    #[test]
    fn one_closed_cycle_is_one_stride_and_a_fragment_is_a_warning() {
        let gait = builtin_trial(0.0, WALKING_PERIOD);
        let one = plan(&gait, gait.span, StrideChoice::Auto);
        assert_eq!(one.strides, vec![(0.0, WALKING_PERIOD)]);
        assert!(one.warnings.is_empty(), "{:?}", one.warnings);
        let gait = builtin_trial(0.0, 3.0 * WALKING_PERIOD);
        let part = plan(&gait, (0.2, 0.9), StrideChoice::Auto);
        assert_eq!(part.run, (0.2, 0.9));
        assert!(
            part.warnings[0].contains("less than one detectable stride") && part.warnings[0].contains("1.100 s"),
            "{:?}",
            part.warnings
        );
        let forced = plan(&gait, gait.span, StrideChoice::Count(3));
        assert_eq!(forced.strides.len(), 3);
        assert!((forced.cycle_period - WALKING_PERIOD).abs() < 1e-12);
    }

    #[test]
    fn implausible_loads_and_flexion_are_named() {
        let gait = builtin_trial(0.0, WALKING_PERIOD);
        assert!(check_peak_load(&gait, gait.span, 800.0, "trial").is_ok());
        let e = check_peak_load(&gait, gait.span, 8000.0, "trial").unwrap_err();
        assert!(e.contains("moments"), "{e}");
        assert!(check_flexion(&gait, &[gait.span], "trial").unwrap().is_empty());
        let mut flat = gait.clone();
        let t: Vec<f64> = (0..=10).map(|k| k as f64 * 0.11).collect();
        flat.angles[0] = Spline::not_a_knot(&t, &t.iter().map(|t| 0.01 * t).collect::<Vec<_>>());
        let e = check_flexion(&flat, &[flat.span], "trial").unwrap_err();
        assert!(e.contains("look like radians"), "{e}");
        let w = check_flexion(&flat, &[(0.0, 0.5), (0.5, 1.1)], "trial");
        assert!(w.is_err(), "{w:?}");
    }
}
