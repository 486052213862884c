//! PNG maps of a per-element field on the cup, seen from its pole (azimuthal equidistant:
//! the distance from the centre is the polar angle, e1 to the right and e2 up), with the
//! contact path drawn on it and a colour bar with units, in the manner of the paper's
//! Figures 8 and 10.

use super::font::draw_text;
use crate::math::PortableMath;
use crate::surface::CupMesh;

const WIDTH: usize = 560;
const HEIGHT: usize = 440;
const CENTRE: (f64, f64) = (220.0, 230.0);
const RADIUS: f64 = 180.0;

/// Viridis, sampled at five stops and interpolated linearly, for `x` in [0, 1].
fn colour(x: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let x = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 } * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    std::array::from_fn(|c| (STOPS[k][c] + f * (STOPS[k + 1][c] - STOPS[k][c])).round() as u8)
}

/// A value as a short label.
pub(super) fn label(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (0.01..1000.0).contains(&a) {
        format!("{v:.3}")
    } else {
        format!("{v:.2e}")
    }
}

/// The row of a polar angle (rad), if inside the mesh.
fn row_of(mesh: &CupMesh, theta: f64) -> Option<usize> {
    let row = (theta / mesh.polar_step) as usize;
    let row = row.min(mesh.rows().saturating_sub(1));
    let (lo, hi) = mesh.row_bounds[row];
    (theta >= lo && theta <= hi).then_some(row)
}

fn plot_point(theta: f64, phi: f64, opening: f64) -> (f64, f64) {
    let r = theta / opening * RADIUS;
    (CENTRE.0 + r * phi.cos_p(), CENTRE.1 - r * phi.sin_p())
}

fn set(image: &mut [u8], x: i64, y: i64, c: [u8; 3]) {
    if (0..WIDTH as i64).contains(&x) && (0..HEIGHT as i64).contains(&y) {
        let i = 3 * (y as usize * WIDTH + x as usize);
        image[i..i + 3].copy_from_slice(&c);
    }
}

fn line(image: &mut [u8], a: (f64, f64), b: (f64, f64), c: [u8; 3]) {
    let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
    for k in 0..=n {
        let f = k as f64 / n as f64;
        let (x, y) = (a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1));
        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            set(image, x as i64 + dx, y as i64 + dy, c);
        }
    }
}

/// Renders `values` (one per element, in `unit`) as a PNG with `title` (up to 45 characters
/// fit) and the contact paths `paths` (one per activity, none for none), each given as
/// (polar angle, azimuth) pairs in rad.
pub fn render_map(mesh: &CupMesh, values: &[f64], paths: &[Vec<(f64, f64)>], title: &str, unit: &str) -> Vec<u8> {
    let mut image = vec![255u8; WIDTH * HEIGHT * 3];
    let opening = mesh.row_bounds.last().map_or(1.0, |b| b.1);
    let max = values.iter().copied().filter(|v| v.is_finite()).fold(0.0, f64::max);
    let min = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(max, f64::min)
        .min(0.0);
    let span = if max > min { max - min } else { 1.0 };
    for py in 0..HEIGHT {
        for px in 0..WIDTH {
            let (dx, dy) = (px as f64 + 0.5 - CENTRE.0, CENTRE.1 - (py as f64 + 0.5));
            let r = dx.hypot(dy);
            if r > RADIUS {
                continue;
            }
            let theta = r / RADIUS * opening;
            let phi = dy.atan2_p(dx).rem_euclid(std::f64::consts::TAU);
            if let Some(row) = row_of(mesh, theta) {
                let col = ((phi / mesh.azimuth_step) as usize).min(mesh.cols() - 1);
                let v = values[row * mesh.cols() + col];
                let i = 3 * (py * WIDTH + px);
                image[i..i + 3].copy_from_slice(&colour((v - min) / span));
            }
        }
    }
    // The rim.
    for k in 0..2000 {
        let a = k as f64 / 2000.0 * std::f64::consts::TAU;
        set(
            &mut image,
            (CENTRE.0 + RADIUS * a.cos_p()) as i64,
            (CENTRE.1 - RADIUS * a.sin_p()) as i64,
            [0, 0, 0],
        );
    }
    for w in paths.iter().flat_map(|path| path.windows(2)) {
        line(
            &mut image,
            plot_point(w[0].0, w[0].1, opening),
            plot_point(w[1].0, w[1].1, opening),
            [255, 255, 255],
        );
    }
    // Colour bar, labels, title.
    let (bar_x, bar_top, bar_bottom) = (440usize, 60usize, 400usize);
    for y in bar_top..bar_bottom {
        let c = colour((bar_bottom - y) as f64 / (bar_bottom - bar_top) as f64);
        for x in bar_x..bar_x + 22 {
            set(&mut image, x as i64, y as i64, c);
        }
    }
    draw_text(&mut image, WIDTH, bar_x - 10, bar_top - 22, &label(max), [0, 0, 0], 2);
    draw_text(&mut image, WIDTH, bar_x - 10, bar_bottom + 6, &label(min), [0, 0, 0], 2);
    draw_text(
        &mut image,
        WIDTH,
        bar_x - 10,
        (bar_top + bar_bottom) / 2 - 7,
        &label(0.5 * (min + max)),
        [0, 0, 0],
        1,
    );
    draw_text(
        &mut image,
        WIDTH,
        bar_x + 28,
        (bar_top + bar_bottom) / 2 + 10,
        unit,
        [0, 0, 0],
        1,
    );
    draw_text(&mut image, WIDTH, 12, 10, title, [0, 0, 0], 2);
    draw_text(
        &mut image,
        WIDTH,
        12,
        HEIGHT - 14,
        if paths.is_empty() {
            "seen from the cup pole: e1 right, e2 up"
        } else {
            "seen from the cup pole: e1 right, e2 up, white: contact path"
        },
        [80, 80, 80],
        1,
    );
    encode(&image, WIDTH, HEIGHT)
}

/// An RGB image of `width` x `height` pixels as PNG bytes.
pub(super) fn encode(image: &[u8], width: usize, height: usize) -> Vec<u8> {
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width as u32, height as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().expect("PNG header into memory");
        writer.write_image_data(image).expect("PNG data into memory");
    }
    bytes
}
