//! The small dense linear algebra of the solver: 3-vectors, a 3×3 solve and a 6×3 least
//! squares by Householder QR (no allocation).

#[inline]
pub(super) fn norm3(v: &[f64; 3]) -> f64 {
    libm::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
}

/// Least-squares solution of the 6×3 system `a x ≈ b` by Householder QR; `None` when rank
/// deficient.
pub(super) fn least_squares_6x3(mut a: [[f64; 3]; 6], mut b: [f64; 6]) -> Option<[f64; 3]> {
    for k in 0..3 {
        let norm = libm::sqrt((k..6).map(|i| a[i][k] * a[i][k]).sum::<f64>());
        if !(norm > 1e-300) {
            return None;
        }
        let alpha = if a[k][k] > 0.0 { -norm } else { norm };
        let mut v = [0.0; 6];
        for i in k..6 {
            v[i] = a[i][k];
        }
        v[k] -= alpha;
        let vv: f64 = (k..6).map(|i| v[i] * v[i]).sum();
        if vv > 0.0 {
            for col in k..3 {
                let dot: f64 = (k..6).map(|i| v[i] * a[i][col]).sum();
                let f = 2.0 * dot / vv;
                for i in k..6 {
                    a[i][col] -= f * v[i];
                }
            }
            let dot: f64 = (k..6).map(|i| v[i] * b[i]).sum();
            let f = 2.0 * dot / vv;
            for i in k..6 {
                b[i] -= f * v[i];
            }
        }
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let mut sum = b[k];
        for col in k + 1..3 {
            sum -= a[k][col] * x[col];
        }
        if !(libm::fabs(a[k][k]) > 1e-300) {
            return None;
        }
        x[k] = sum / a[k][k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Solves the 3×3 system `m x = b` by Cramer's rule; `None` when singular.
pub(super) fn solve3(m: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |a: &[[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if !(d.is_finite() && libm::fabs(d) > 1e-300) {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xi) in x.iter_mut().enumerate() {
        let mut a = *m;
        for row in 0..3 {
            a[row][col] = b[row];
        }
        *xi = det(&a) / d;
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}
