//! Brent's bracketed root finder (inverse quadratic interpolation, secant and bisection).
//! Twin of the `brent` loops in the WGSL kernels.

/// A root with the value its function returned there.
#[derive(Clone, Copy, Debug)]
pub struct Root<T> {
    /// Abscissa of the root.
    pub x: f64,
    /// Function value there.
    pub fx: f64,
    /// What the function computed alongside its value at `x`.
    pub aux: T,
    /// Whether the bracket shrank below the tolerance within the iteration bound.
    pub converged: bool,
}

/// Finds a root of `f` in the bracket `[a, b]` (`fa`, `fb` of opposite signs, or one zero)
/// to the absolute tolerance `tol`, using at most `max_iter` evaluations. Converged when
/// the bracket is within `tol1 = 2 eps |b| + tol / 2` of `b`, or when the interpolation
/// step from `b` is itself below `tol1`: the classic algorithm then spends one more
/// evaluation on a step of `tol1` only to close the bracket; this one returns `b` (a
/// tenth of the hover path's evaluations; the WGSL twins do the same).
/// `f` returns its value and a by-product that is kept for the final point.
#[allow(clippy::too_many_arguments)]
pub fn brent<T: Copy>(
    mut f: impl FnMut(f64) -> (f64, T),
    mut a: f64,
    mut fa: f64,
    aux_a_in: T,
    mut b: f64,
    mut fb: f64,
    aux_b_in: T,
    tol: f64,
    max_iter: u32,
) -> Root<T> {
    // `aux` belongs to b, `aux_a` to a, `aux_c` to c.
    let mut aux = aux_b_in;
    let mut aux_a = aux_a_in;
    if fa.abs() < fb.abs() {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
        std::mem::swap(&mut aux, &mut aux_a);
    }
    let (mut c, mut fc, mut aux_c) = (a, fa, aux_a);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) && fb != 0.0 {
            c = a;
            fc = fa;
            aux_c = aux_a;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            fa = fb;
            aux_a = aux;
            b = c;
            fb = fc;
            aux = aux_c;
            c = a;
            fc = fa;
            aux_c = aux_a;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Root { x: b, fx: fb, aux, converged: true };
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        if d.abs() <= tol1 {
            // The interpolated correction is below the tolerance: b is the root to within
            // tol1 (Brent would take a step of tol1 only to close the bracket).
            return Root { x: b, fx: fb, aux, converged: true };
        }
        a = b;
        fa = fb;
        aux_a = aux;
        b += d;
        let (v, x_aux) = f(b);
        fb = v;
        aux = x_aux;
    }
    Root { x: b, fx: fb, aux, converged: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cubic_root() {
        let f = |x: f64| (x * x * x - 2.0 * x - 5.0, ());
        let root = brent(f, 2.0, f(2.0).0, (), 3.0, f(3.0).0, (), 1e-14, 100);
        assert!(root.converged);
        assert!((root.x - 2.094_551_481_542_327).abs() < 1e-13);
    }

    #[test]
    fn keeps_the_by_product_of_the_final_point() {
        let f = |x: f64| (x - 0.3, x * 10.0);
        let root = brent(f, 0.0, -0.3, 0.0, 1.0, 0.7, 10.0, 1e-14, 100);
        assert!((root.aux - root.x * 10.0).abs() < 1e-12);
    }
}
