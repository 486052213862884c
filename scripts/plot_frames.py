#!/usr/bin/env python3
"""Draws docs/frames.png: HipWear's pelvis frame, the cup orientation (docs/model.md section 1) and
the sign conventions of the hip load, for a right hip.

    .venv/bin/python scripts/plot_frames.py            # writes docs/frames.png

The geometry is computed from docs/model.md's formulas (cup opening o = (sin RA, -cos RA cos RI,
cos RA sin RI)) at the default RI = 45 deg, RA = 15 deg, and the drive at the builtin cycle's
first load peak (read from `target/release/hipwear cycle builtin_walking`, pelvis frame).
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
RI, RA = np.radians(45.0), np.radians(15.0)
OPENING = np.array([np.sin(RA), -np.cos(RA) * np.cos(RI), np.cos(RA) * np.sin(RI)])  # X, Y, Z
CLI = os.path.join(ROOT, "target", "release", "hipwear")


def builtin_drive_at_first_peak():
    """The builtin drive at its largest load in the first 30% of the cycle, N, pelvis frame."""
    import subprocess

    table = subprocess.run([CLI, "cycle", "builtin_walking"], capture_output=True, text=True, check=True).stdout
    rows = np.array([[float(x) for x in line.split(",")] for line in table.strip().splitlines()[1:]])
    first = rows[rows[:, 0] < 0.3]
    return first[np.argmax(np.linalg.norm(first[:, 1:4], axis=1)), 1:4]


DRIVE = builtin_drive_at_first_peak()


def arrow(ax, start, vector, colour, text, offset=(0.0, 0.0)):
    ax.annotate("", xy=start + vector, xytext=start, arrowprops=dict(arrowstyle="-|>", color=colour, lw=2))
    end = start + vector
    ax.text(end[0] + offset[0], end[1] + offset[1], text, color=colour, fontsize=10)


def cup(ax, axis2d, radius=1.0):
    """A hemispherical cup seen along the third axis: the arc of +-90 deg about the pole."""
    pole = -axis2d / np.linalg.norm(axis2d)
    angle = np.arctan2(pole[1], pole[0])
    t = np.linspace(angle - np.pi / 2, angle + np.pi / 2, 100)
    ax.fill_between(1.12 * radius * np.cos(t), 1.12 * radius * np.sin(t), alpha=0)  # keeps limits
    ax.plot(radius * np.cos(t), radius * np.sin(t), color="#444", lw=6, solid_capstyle="butt")
    ax.plot(0.93 * radius * np.cos(t), 0.93 * radius * np.sin(t), color="#c9a227", lw=3)
    head = plt.Circle((0.04 * pole[0], 0.04 * pole[1]), 0.86 * radius, color="#bbb", zorder=0)
    ax.add_patch(head)


def frontal(ax):
    """Seen from behind (X into the page): Z lateral to the right, Y superior up."""
    o = OPENING[[2, 1]]  # (Z, Y)
    cup(ax, o)
    axis = o / np.linalg.norm(o)
    ax.plot([0, 1.6 * axis[0]], [0, 1.6 * axis[1]], "k--", lw=1)
    ax.plot([0, 0], [0, -1.6], "k:", lw=1)
    t = np.linspace(-np.pi / 2, np.arctan2(axis[1], axis[0]), 30)
    ax.plot(0.55 * np.cos(t), 0.55 * np.sin(t), "k", lw=1)
    ax.text(0.18, -0.75, "RI", fontsize=11)
    ax.text(1.6 * axis[0] + 0.05, 1.6 * axis[1] - 0.1, "o", fontsize=10)
    drive = DRIVE[[2, 1]] / np.linalg.norm(DRIVE) * 1.1
    arrow(ax, np.zeros(2), drive, "#c0392b", "drive F_f\n(on the head,\ninto the cup)", (-0.55, 0.05))
    arrow(ax, np.zeros(2), -drive, "#2471a3", "joint reaction\n(pelvis on femur)\n= -F_f", (0.05, -0.3))
    arrow(ax, np.array([-1.75, -1.75]), np.array([0.6, 0]), "k", "Z lateral", (0.05, -0.05))
    arrow(ax, np.array([-1.75, -1.75]), np.array([0, 0.6]), "k", "Y superior", (-0.1, 0.08))
    ax.text(-1.85, -1.95, "X anterior: into the page", fontsize=9)
    ax.set_title("frontal plane, right hip seen from behind")


def transverse(ax):
    """Seen from above (Y out of the page): Z lateral to the right, X anterior up."""
    o = OPENING[[2, 0]]  # (Z, X)
    cup(ax, o)
    axis = o / np.linalg.norm(o)
    ax.plot([0, 1.6 * axis[0]], [0, 1.6 * axis[1]], "k--", lw=1)
    ax.plot([0, 1.6], [0, 0], "k:", lw=1)
    t = np.linspace(0, np.arctan2(axis[1], axis[0]), 30)
    ax.plot(0.7 * np.cos(t), 0.7 * np.sin(t), "k", lw=1)
    ax.text(0.75, 0.08, "anteversion", fontsize=10)
    ax.text(1.6 * axis[0] - 0.9, 1.6 * axis[1] + 0.12, "cup opening o", fontsize=10)
    arrow(ax, np.array([-1.75, -1.75]), np.array([0.6, 0]), "k", "Z lateral", (0.05, -0.05))
    arrow(ax, np.array([-1.75, -1.75]), np.array([0, 0.6]), "k", "X anterior", (-0.1, 0.08))
    ax.text(-1.85, -1.95, "Y superior: out of the page", fontsize=9)
    ax.set_title("transverse plane, seen from above")


def conventions(ax):
    ax.axis("off")
    text = (
        "Pelvis frame (OpenSim/ISB): X anterior, Y superior, Z lateral (right hip).\n"
        "Cup opening o = (sin RA, -cos RA cos RI, cos RA sin RI); pole p = -o.\n\n"
        "Hip angles: OpenSim hip_flexion about pelvis Z, then hip_adduction\n"
        "about the new X, then hip_rotation about the new Y (body-fixed Z-X-Y).\n\n"
        "Load input hip_force_x/y/z:\n"
        "  load_convention = drive: F_f pushing the head into the cup\n"
        "  load_convention = joint_reaction: the pelvis on the femur (-F_f),\n"
        "    e.g. OpenSim JointReaction hip_r_on_femur_r, Bergmann/OrthoLoad\n"
        "  load_frame = pelvis, or femur (rotated with the hip angles)\n"
        "  ground (files only): turned into the pelvis frame with pelvis_tilt,\n"
        "    pelvis_list, pelvis_rotation (body-fixed Z-X-Y)\n\n"
        "Left hip (side = left): vectors mirrored Z -> -Z on the way in and\n"
        "out; OpenSim's _l angles are anatomical and used unchanged.\n\n"
        "Output contact_force_x/y/z: the cup on the head, pelvis frame."
    )
    ax.text(0.0, 1.0, text, va="top", family="monospace", fontsize=8.6)


def main():
    fig = plt.figure(figsize=(15, 5.2))
    grid = fig.add_gridspec(1, 3, width_ratios=[1, 1, 1.25])
    for k, draw in enumerate([frontal, transverse]):
        ax = fig.add_subplot(grid[k])
        draw(ax)
        ax.set_aspect("equal")
        ax.set_xlim(-2.0, 2.0)
        ax.set_ylim(-2.1, 2.0)
        ax.set_xticks([])
        ax.set_yticks([])
    conventions(fig.add_subplot(grid[2]))
    fig.suptitle(f"HipWear frames and conventions (RI = {np.degrees(RI):.0f} deg, RA = {np.degrees(RA):.0f} deg)")
    fig.tight_layout()
    path = os.path.join(ROOT, "docs", "frames.png")
    fig.savefig(path, dpi=100)
    print(f"written {path}")


if __name__ == "__main__":
    main()
