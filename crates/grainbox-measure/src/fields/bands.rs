//! Means over bands of columns: how a field differs at the side walls from the middle of
//! the box (the paper's colder, denser gas along dissipative walls).

use super::Fields;

impl Fields {
    /// Mass-weighted mean of the per-cell values `v` and its standard error (from the
    /// per-cell errors `se`, the cells taken as independent) over the valid cells of
    /// columns `cols` in the rows with y < `y_max` mm; in the unit of `v`.
    pub fn band_mean(&self, v: &[f64], se: &[f64], cols: &[usize], y_max: f64) -> (f64, f64) {
        let (mut s, mut w, mut e2) = (0.0, 0.0, 0.0);
        for iy in (0..self.ny).filter(|&iy| self.y[iy] < y_max) {
            for &ix in cols {
                let c = self.index(ix, iy);
                if self.valid[c] && v[c].is_finite() && se[c].is_finite() {
                    s += self.number[c] * v[c];
                    e2 += (self.number[c] * se[c]).powi(2);
                    w += self.number[c];
                }
            }
        }
        (s / w, e2.sqrt() / w)
    }

    /// The mean of `v` over the two outermost columns at each side wall minus its mean
    /// over the two middle columns, in the rows with y < `y_max` mm, and the standard
    /// error of that difference; in the unit of `v`.
    pub fn walls_minus_middle(&self, v: &[f64], se: &[f64], y_max: f64) -> (f64, f64) {
        let walls = [0, 1, self.nx - 2, self.nx - 1];
        let middle = [self.nx / 2 - 1, self.nx / 2];
        let (w, we) = self.band_mean(v, se, &walls, y_max);
        let (m, me) = self.band_mean(v, se, &middle, y_max);
        (w - m, libm::hypot(we, me))
    }
}
