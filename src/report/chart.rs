//! A PNG of the yearly figures (`yearly.png`): one bar per year of service for the linear and
//! the volumetric wear in that year, and the peak contact pressure, each panel scaled to its
//! own largest value, drawn with the maps' own font.

use super::font::draw_text;
use super::png::{encode, label};
use crate::summary::YearSummary;

const WIDTH: usize = 720;
const PANEL_HEIGHT: usize = 170;
const TOP: usize = 40;
const LEFT: usize = 90;
const RIGHT: usize = 20;

/// A panel: its title, the figure it draws, its colour.
type Panel = (&'static str, fn(&YearSummary) -> f64, [u8; 3]);

fn fill(image: &mut [u8], (x0, y0): (usize, usize), (x1, y1): (usize, usize), c: [u8; 3]) {
    for y in y0..y1.min(image.len() / (3 * WIDTH)) {
        for x in x0..x1.min(WIDTH) {
            let i = 3 * (y * WIDTH + x);
            image[i..i + 3].copy_from_slice(&c);
        }
    }
}

/// The yearly rates as a PNG: linear wear (mm per year), volumetric wear (mm^3 per year) and
/// peak contact pressure (MPa) per year of service, titled `title`.
pub fn yearly_png(years: &[YearSummary], title: &str) -> Vec<u8> {
    let panels: [Panel; 3] = [
        ("linear wear in the year, mm", |y| y.linear_wear_mm, [59, 82, 139]),
        (
            "volumetric wear in the year, mm^3",
            |y| y.volumetric_wear_mm3,
            [33, 145, 140],
        ),
        (
            "peak contact pressure, MPa",
            |y| y.peak_contact_pressure_mpa,
            [200, 120, 40],
        ),
    ];
    let height = TOP + panels.len() * PANEL_HEIGHT + 30;
    let mut image = vec![255u8; WIDTH * height * 3];
    draw_text(&mut image, WIDTH, 12, 10, title, [0, 0, 0], 2);
    let n = years.len().max(1);
    let slot = (WIDTH - LEFT - RIGHT) / n;
    for (k, (name, value, colour)) in panels.iter().enumerate() {
        let top = TOP + k * PANEL_HEIGHT;
        let (bar_top, bar_bottom) = (top + 22, top + PANEL_HEIGHT - 22);
        draw_text(&mut image, WIDTH, LEFT, top + 4, name, [0, 0, 0], 1);
        let largest = years.iter().map(value).fold(0.0, f64::max);
        let scale = if largest > 0.0 {
            (bar_bottom - bar_top) as f64 / largest
        } else {
            0.0
        };
        fill(&mut image, (LEFT - 2, bar_top), (LEFT - 1, bar_bottom + 1), [0, 0, 0]);
        fill(
            &mut image,
            (LEFT - 2, bar_bottom),
            (WIDTH - RIGHT, bar_bottom + 1),
            [0, 0, 0],
        );
        draw_text(&mut image, WIDTH, 8, bar_top, &label(largest), [0, 0, 0], 1);
        draw_text(&mut image, WIDTH, 8, bar_bottom - 8, "0", [0, 0, 0], 1);
        for (i, y) in years.iter().enumerate() {
            let x0 = LEFT + i * slot + slot / 6;
            let x1 = LEFT + (i + 1) * slot - slot / 6;
            let h = (value(y) * scale).round().max(0.0) as usize;
            fill(
                &mut image,
                (x0, bar_bottom - h.min(bar_bottom - bar_top)),
                (x1.max(x0 + 1), bar_bottom),
                *colour,
            );
            draw_text(&mut image, WIDTH, x0, bar_bottom + 4, &y.year.to_string(), [0, 0, 0], 1);
        }
    }
    draw_text(&mut image, WIDTH, LEFT, height - 16, "year of service", [80, 80, 80], 1);
    encode(&image, WIDTH, height)
}
