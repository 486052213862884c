//! The one place where a source's load convention, frame and the hip side are turned into
//! the model's frame: the drive F_f of Eq. 35 in the right-hip pelvis frame (docs/model.md
//! section 1).

use super::kinematics::{angular_velocity, femur_rotation};
use super::GaitSample;
use crate::params::{LoadConvention, LoadFrame, Side};
use nalgebra::Vector3;

/// How a source's load vector is to be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LoadSpec {
    /// Sign convention.
    pub convention: LoadConvention,
    /// Frame of the vector.
    pub frame: LoadFrame,
}

/// The input in the model's frame (right-hip pelvis frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipDrive {
    /// The drive F_f of Eq. 35 at the head centre, N.
    pub force: Vector3<f64>,
    /// The head's angular velocity, rad/s.
    pub omega: Vector3<f64>,
}

/// Mirrors a pelvis-frame vector between a left hip and the modelled right hip (Z -> -Z);
/// the identity for a right hip. Its own inverse: used on inputs and on outputs.
pub fn mirror_for_side(v: Vector3<f64>, side: Side) -> Vector3<f64> {
    match side {
        Side::Right => v,
        Side::Left => Vector3::new(v.x, v.y, -v.z),
    }
}

/// The drive F_f of Eq. 35 in the right-hip pelvis frame, N: mirror a left hip's vector,
/// rotate a femur-frame vector with R, and negate a joint reaction.
pub fn drive_force(sample: &GaitSample, spec: LoadSpec, side: Side) -> Vector3<f64> {
    let mut f = mirror_for_side(sample.load, side);
    if spec.frame == LoadFrame::Femur {
        f = femur_rotation(sample.angles) * f;
    }
    match spec.convention {
        LoadConvention::Drive => f,
        LoadConvention::JointReaction => -f,
    }
}

/// Both the drive and the angular velocity (angles are anatomical on both sides, so they are
/// used unchanged).
pub fn resolve(sample: &GaitSample, spec: LoadSpec, side: Side) -> HipDrive {
    HipDrive {
        force: drive_force(sample, spec, side),
        omega: angular_velocity(sample.angles, sample.rates),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> GaitSample {
        GaitSample {
            load: Vector3::new(100.0, 2000.0, -500.0),
            angles: [0.3, 0.1, -0.05],
            rates: [1.0, 0.2, 0.1],
        }
    }

    #[test]
    fn joint_reaction_is_the_negated_drive() {
        let drive = LoadSpec {
            convention: LoadConvention::Drive,
            frame: LoadFrame::Pelvis,
        };
        let reaction = LoadSpec {
            convention: LoadConvention::JointReaction,
            ..drive
        };
        let s = sample();
        assert_eq!(
            drive_force(&s, drive, Side::Right),
            -drive_force(&s, reaction, Side::Right)
        );
    }

    #[test]
    fn femur_frame_is_rotated_into_the_pelvis() {
        let spec = LoadSpec {
            convention: LoadConvention::Drive,
            frame: LoadFrame::Femur,
        };
        let s = sample();
        let f = drive_force(&s, spec, Side::Right);
        assert!((f - femur_rotation(s.angles) * s.load).norm() < 1e-9);
        assert!((f.norm() - s.load.norm()).abs() < 1e-9);
    }

    #[test]
    fn a_left_hip_is_mirrored_before_rotation() {
        let spec = LoadSpec {
            convention: LoadConvention::Drive,
            frame: LoadFrame::Femur,
        };
        let mut left = sample();
        left.load.z = -left.load.z;
        let right = drive_force(&sample(), spec, Side::Right);
        assert!((drive_force(&left, spec, Side::Left) - right).norm() < 1e-12);
    }
}
