//! The compute engine of the cup surface, private to the crate: the SIMD kernel that applies a
//! batch of samples to the sums ([`kernel`], over the vector lanes of [`lanes`]), the batch
//! types ([`batch`]), the kernel threads ([`threads`]), the blocked damage evaluation
//! ([`damage_block`]) and its branch-free vector math ([`vecmath`]), and the patch sums of the
//! evolved surface ([`evolved_patch`]). The physics modules of [`super`] call it; it uses their leaves (mesh, patch, cross-shear, wear laws), never the
//! modules that call it. One of the two rooms of `unsafe` code (SIMD intrinsics and the thread
//! hand-off); the other is `crate::fmi2::exports`.

pub(crate) mod batch;
pub(crate) mod damage_block;
pub(crate) mod evolved_patch;
pub(crate) mod kernel;
pub(crate) mod lanes;
pub(crate) mod terms;
pub(crate) mod threads;
pub(crate) mod vecmath;
