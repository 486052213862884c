//! Not-a-knot cubic splines (de Boor, A Practical Guide to Splines, chapter IV) through
//! tabulated signals: values and first derivatives, so that angle rates come from the spline.

/// A cubic spline through `(t_i, y_i)`: on `[t_i, t_i+1]`,
/// `y = a_i + b_i s + c_i s^2 + d_i s^3` with `s = t - t_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    knots: Vec<f64>,
    coefficients: Vec<[f64; 4]>,
}

impl Spline {
    /// The not-a-knot spline through the points (at least two; strictly increasing `t`).
    /// Two points give a line, three a parabola (not-a-knot on both ends).
    pub fn not_a_knot(t: &[f64], y: &[f64]) -> Spline {
        assert!(t.len() == y.len() && t.len() >= 2, "a spline needs two points or more");
        let n = t.len();
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let slopes: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let m = if n == 2 {
            vec![slopes[0]; 2]
        } else if n == 3 {
            // The parabola through three points: its derivative at each point.
            let a = (slopes[1] - slopes[0]) / (t[2] - t[0]);
            vec![slopes[0] - a * h[0], slopes[0] + a * h[0], slopes[1] + a * h[1]]
        } else {
            derivatives_not_a_knot(&h, &slopes)
        };
        let coefficients = (0..n - 1)
            .map(|i| {
                let c = (3.0 * slopes[i] - 2.0 * m[i] - m[i + 1]) / h[i];
                let d = (m[i] + m[i + 1] - 2.0 * slopes[i]) / (h[i] * h[i]);
                [y[i], m[i], c, d]
            })
            .collect();
        Spline {
            knots: t.to_vec(),
            coefficients,
        }
    }

    fn segment(&self, t: f64) -> (usize, f64) {
        let last = self.coefficients.len() - 1;
        let i = match self.knots.binary_search_by(|k| k.total_cmp(&t)) {
            Ok(i) => i.min(last),
            Err(0) => 0,
            Err(i) => (i - 1).min(last),
        };
        (i, t - self.knots[i])
    }

    /// Value at `t` (the end segments extend the cubic beyond the data).
    pub fn value(&self, t: f64) -> f64 {
        let (i, s) = self.segment(t);
        let [a, b, c, d] = self.coefficients[i];
        a + s * (b + s * (c + s * d))
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        let (i, s) = self.segment(t);
        let [_, b, c, d] = self.coefficients[i];
        b + s * (2.0 * c + 3.0 * s * d)
    }

    /// First and last knot.
    pub fn span(&self) -> (f64, f64) {
        (self.knots[0], self.knots[self.knots.len() - 1])
    }

    /// The knots `t_i`, s.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The values at the knots, `y_i` (the last one from its segment's cubic, to round-off).
    pub fn knot_values(&self) -> Vec<f64> {
        let mut values: Vec<f64> = self.coefficients.iter().map(|c| c[0]).collect();
        values.push(self.value(self.knots[self.knots.len() - 1]));
        values
    }
}

/// Knot derivatives of the not-a-knot spline: the tridiagonal system of the C2 conditions with
/// not-a-knot end rows (third derivative continuous at the second and the last-but-one knot),
/// solved by Thomas' algorithm after eliminating the end rows' extra entries.
fn derivatives_not_a_knot(h: &[f64], s: &[f64]) -> Vec<f64> {
    let n = h.len() + 1;
    let (mut lower, mut diag, mut upper, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // First row (de Boor): h1 m0 + (h0 + h1) m1 = ((h0 + 2(h0 + h1)) h1 s0 + h0^2 s1) / (h0 + h1).
    diag[0] = h[1];
    upper[0] = h[0] + h[1];
    rhs[0] = ((h[0] + 2.0 * (h[0] + h[1])) * h[1] * s[0] + h[0] * h[0] * s[1]) / (h[0] + h[1]);
    for i in 1..n - 1 {
        lower[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        upper[i] = h[i - 1];
        rhs[i] = 3.0 * (h[i] * s[i - 1] + h[i - 1] * s[i]);
    }
    let (a, b) = (h[n - 2], h[n - 3]);
    lower[n - 1] = a + b;
    diag[n - 1] = b;
    rhs[n - 1] = ((a + 2.0 * (a + b)) * b * s[n - 2] + a * a * s[n - 3]) / (a + b);
    // Thomas' algorithm.
    for i in 1..n {
        let w = lower[i] / diag[i - 1];
        diag[i] -= w * upper[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubics_are_reproduced_exactly() {
        // A not-a-knot spline is exact for any cubic, whatever the knots.
        let t: Vec<f64> = [0.0, 0.3, 0.7, 1.0, 1.6, 2.0, 2.9].to_vec();
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x * x * x;
        let df = |x: f64| -2.0 + x - 0.9 * x * x;
        let y: Vec<f64> = t.iter().map(|&x| f(x)).collect();
        let s = Spline::not_a_knot(&t, &y);
        for k in 0..=60 {
            let x = k as f64 * 2.9 / 60.0;
            assert!((s.value(x) - f(x)).abs() < 1e-12, "{x}");
            assert!((s.derivative(x) - df(x)).abs() < 1e-11, "{x}");
        }
    }

    #[test]
    fn few_points_give_lines_and_parabolas() {
        let s = Spline::not_a_knot(&[0.0, 2.0], &[1.0, 5.0]);
        assert!((s.value(1.0) - 3.0).abs() < 1e-15 && (s.derivative(0.5) - 2.0).abs() < 1e-15);
        let s = Spline::not_a_knot(&[0.0, 1.0, 3.0], &[0.0, 1.0, 9.0]);
        assert!((s.value(2.0) - 4.0).abs() < 1e-12 && (s.derivative(2.0) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn a_sine_converges_at_fourth_order() {
        let err = |n: usize| {
            let t: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64 * 3.0).collect();
            let y: Vec<f64> = t.iter().map(|x| x.sin()).collect();
            let s = Spline::not_a_knot(&t, &y);
            (0..1000)
                .map(|k| (s.value(k as f64 * 0.003) - (k as f64 * 0.003).sin()).abs())
                .fold(0.0, f64::max)
        };
        let order = (err(20) / err(40)).log2();
        assert!(order > 3.7, "{order}");
    }
}
