//! The point nearest to the origin in a polyhedron `G u ≥ h`, exactly (least-distance
//! programming, Lawson & Hanson, *Solving Least Squares Problems*, ch. 23): by the
//! non-negative least squares of the dual ([`nnls`], their algorithm NNLS). The jam
//! answer uses it where sequential impulses converge too slowly: contacts whose normals
//! are nearly parallel (a row of disks squeezed in a slot) converge like 1 − n_y² per sweep.
//!
//! Dense and small (a jam has a few disks and contacts); `f64`; deterministic.

/// A dense matrix, row-major: `rows` × `cols`.
#[derive(Clone, Debug)]
pub struct Dense {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// The entries, row after row.
    pub data: Vec<f64>,
}

impl Dense {
    /// A `rows` × `cols` matrix of zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    /// Entry (r, c).
    #[inline]
    pub fn at(&self, r: usize, c: usize) -> f64 {
        self.data[r * self.cols + c]
    }

    /// Entry (r, c), to change.
    #[inline]
    pub fn at_mut(&mut self, r: usize, c: usize) -> &mut f64 {
        &mut self.data[r * self.cols + c]
    }
}

/// The u of least Euclidean norm with `g u ≥ h` row by row, or `None` when there is none
/// (the rows contradict each other). The rows a first solution misses by round-off (it
/// is accurate to about ε·‖u‖ / the least angle between rows) are met by a second
/// solution of what is left, added on.
pub fn least_distance(g: &Dense, h: &[f64]) -> Option<Vec<f64>> {
    let mut u = least_distance_once(g, h)?;
    let left: Vec<f64> = (0..g.rows)
        .map(|r| h[r] - (0..g.cols).map(|c| g.at(r, c) * u[c]).sum::<f64>())
        .collect();
    if left.iter().any(|&b| b > 0.0)
        && let Some(du) = least_distance_once(g, &left)
    {
        u.iter_mut().zip(du).for_each(|(x, d)| *x += d);
    }
    Some(u)
}

/// One solution of [`least_distance`], by the dual's non-negative least squares.
fn least_distance_once(g: &Dense, h: &[f64]) -> Option<Vec<f64>> {
    let (m, n) = (g.rows, g.cols);
    debug_assert_eq!(h.len(), m);
    if h.iter().all(|&b| b <= 0.0) {
        return Some(vec![0.0; n]);
    }
    // E = [Gᵀ; hᵀ] ((n + 1) × m), f = (0, …, 0, 1): min ‖E λ − f‖, λ ≥ 0.
    let mut e = Dense::zeros(n + 1, m);
    for (r, &b) in h.iter().enumerate() {
        for c in 0..n {
            *e.at_mut(c, r) = g.at(r, c);
        }
        *e.at_mut(n, r) = b;
    }
    let mut f = vec![0.0; n + 1];
    f[n] = 1.0;
    let lambda = nnls(&e, &f);
    // The residual r = E λ − f; u = −r[..n] / r[n].
    let mut r: Vec<f64> = (0..=n)
        .map(|i| (0..m).map(|j| e.at(i, j) * lambda[j]).sum::<f64>() - f[i])
        .collect();
    let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm <= 1e-12 || r[n] >= 0.0 {
        return None;
    }
    let scale = -1.0 / r[n];
    r.truncate(n);
    Some(r.into_iter().map(|x| x * scale).collect())
}

/// The λ ≥ 0 that minimises ‖a λ − b‖ (Lawson and Hanson's active-set algorithm NNLS;
/// each step solves the passive columns' least squares by Householder QR).
pub fn nnls(a: &Dense, b: &[f64]) -> Vec<f64> {
    let (m, n) = (a.rows, a.cols);
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    let tol = 1e-14 * (1.0 + a.data.iter().fold(0.0f64, |s, v| s.max(v.abs())));
    let residual = |x: &[f64]| -> Vec<f64> {
        (0..m)
            .map(|i| b[i] - (0..n).map(|j| a.at(i, j) * x[j]).sum::<f64>())
            .collect()
    };
    for _outer in 0..3 * n + 3 {
        let r = residual(&x);
        // The gradient of −½‖r‖²: w = aᵀ r.
        let w: Vec<f64> = (0..n)
            .map(|j| (0..m).map(|i| a.at(i, j) * r[i]).sum())
            .collect();
        let Some(t) = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&p, &q| w[p].total_cmp(&w[q]))
        else {
            break;
        };
        passive[t] = true;
        for _inner in 0..3 * n + 3 {
            let cols: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
            let z = least_squares(a, b, &cols);
            if z.iter().all(|&v| v > 0.0) {
                x = vec![0.0; n];
                for (k, &j) in cols.iter().enumerate() {
                    x[j] = z[k];
                }
                break;
            }
            // Step from x towards z until the first passive value reaches 0.
            let mut alpha = 1.0f64;
            for (k, &j) in cols.iter().enumerate() {
                if z[k] <= 0.0 {
                    alpha = alpha.min(x[j] / (x[j] - z[k]));
                }
            }
            for (k, &j) in cols.iter().enumerate() {
                x[j] += alpha * (z[k] - x[j]);
                if x[j] <= tol {
                    x[j] = 0.0;
                    passive[j] = false;
                }
            }
            if cols.iter().all(|&j| !passive[j]) {
                break;
            }
        }
    }
    x
}

/// The least-squares solution of `a[:, cols] z = b` by Householder QR (columns that are
/// dependent on earlier ones get 0).
fn least_squares(a: &Dense, b: &[f64], cols: &[usize]) -> Vec<f64> {
    let (m, k) = (a.rows, cols.len());
    let mut q = Dense::zeros(m, k);
    for (c, &j) in cols.iter().enumerate() {
        for i in 0..m {
            *q.at_mut(i, c) = a.at(i, j);
        }
    }
    let mut rhs = b.to_vec();
    let mut diag = vec![0.0; k];
    for c in 0..k.min(m) {
        let norm = (c..m).map(|i| q.at(i, c) * q.at(i, c)).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if q.at(c, c) > 0.0 { -norm } else { norm };
        // v = x − α e_c, stored in place of the column.
        *q.at_mut(c, c) -= alpha;
        let vnorm2 = (c..m).map(|i| q.at(i, c) * q.at(i, c)).sum::<f64>();
        diag[c] = alpha;
        if vnorm2 == 0.0 {
            continue;
        }
        for cc in c + 1..k {
            let dot = (c..m).map(|i| q.at(i, c) * q.at(i, cc)).sum::<f64>();
            let s = 2.0 * dot / vnorm2;
            for i in c..m {
                let v = q.at(i, c);
                *q.at_mut(i, cc) -= s * v;
            }
        }
        let dot = (c..m).map(|i| q.at(i, c) * rhs[i]).sum::<f64>();
        let s = 2.0 * dot / vnorm2;
        for (i, r) in rhs.iter_mut().enumerate().skip(c) {
            *r -= s * q.at(i, c);
        }
    }
    // Back substitution on R (diagonal in `diag`, above it in q).
    let scale = diag.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let mut z = vec![0.0; k];
    for c in (0..k.min(m)).rev() {
        if diag[c].abs() <= 1e-12 * scale {
            continue;
        }
        let s: f64 = (c + 1..k).map(|cc| q.at(c, cc) * z[cc]).sum();
        z[c] = (rhs[c] - s) / diag[c];
    }
    z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(rows: usize, cols: usize, data: &[f64]) -> Dense {
        Dense {
            rows,
            cols,
            data: data.to_vec(),
        }
    }

    #[test]
    fn one_half_plane_projects_onto_its_edge() {
        // x + y ≥ 2: the nearest point is (1, 1).
        let u = least_distance(&dense(1, 2, &[1.0, 1.0]), &[2.0]).unwrap();
        assert!(
            (u[0] - 1.0).abs() < 1e-12 && (u[1] - 1.0).abs() < 1e-12,
            "{u:?}"
        );
    }

    #[test]
    fn the_origin_is_kept_when_it_is_feasible() {
        let u = least_distance(&dense(2, 2, &[1.0, 0.0, 0.0, 1.0]), &[-1.0, 0.0]).unwrap();
        assert_eq!(u, vec![0.0, 0.0]);
    }

    #[test]
    fn contradicting_rows_have_no_answer() {
        // x ≥ 1 and −x ≥ 1.
        assert!(least_distance(&dense(2, 1, &[1.0, -1.0]), &[1.0, 1.0]).is_none());
    }

    #[test]
    fn a_narrow_wedge_is_solved_exactly() {
        // A point pressed between two nearly opposite normals tilted up by 1e-4: x·n ≥ 1e-3
        // on both needs y = 1e-3 / 1e-4 = 10 (to the tilt's order), x = 0.
        let t = 1e-4f64;
        let c = (1.0 - t * t).sqrt();
        let u = least_distance(&dense(2, 2, &[c, t, -c, t]), &[1e-3, 1e-3]).unwrap();
        assert!(u[0].abs() < 1e-9, "{u:?}");
        assert!((u[1] - 1e-3 / t).abs() < 1e-6, "{u:?}");
        for (row, b) in [([c, t], 1e-3), ([-c, t], 1e-3)] {
            let met = row[0] * u[0] + row[1] * u[1];
            assert!(met >= b * (1.0 - 1e-12), "{met} < {b}");
        }
    }

    #[test]
    fn nnls_matches_an_unconstrained_solution_that_is_positive() {
        let a = dense(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let x = nnls(&a, &[1.0, 2.0, 3.0]);
        assert!(
            (x[0] - 1.0).abs() < 1e-12 && (x[1] - 2.0).abs() < 1e-12,
            "{x:?}"
        );
        let x = nnls(&a, &[-1.0, 2.0, 1.0]);
        assert_eq!(x[0], 0.0);
        assert!((x[1] - 1.5).abs() < 1e-12, "{x:?}");
    }
}
