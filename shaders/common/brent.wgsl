// Brent's method, the twin of `src/cpu/brent.rs`, shared by the annulus solve
// (`common/annulus.wgsl`), the trim (`hover.wgsl`) and the forward inflow solves
// (`forward.wgsl`). WGSL cannot pass the function, so the caller evaluates it:
// `brent_begin` orders the bracket, `brent_step` runs one iteration up to its next point
// `b` (or says that b has converged), and the caller evaluates f(b) into `fb`. What the
// caller computes alongside each point (an element, the rotor loads) stays with it,
// moved as the bits `brent_step` returns say.

// The scalars of `brent`: the points a, b, c with their values, the step `dd` (the CPU's
// `d`) and the step before it `e`.
struct Brent {
    a: f32,
    fa: f32,
    b: f32,
    fb: f32,
    c: f32,
    fc: f32,
    dd: f32,
    e: f32,
}

// `brent_step` bit: c took a's point (by-product of c = that of a).
const BRENT_C_FROM_A: u32 = 1u;
// `brent_step` bit: a took b's point, b took c's, c took a's new one (a = b, b = c, c = a).
const BRENT_ROTATE: u32 = 2u;
// `brent_step` bit: b is the root. Without it, a took b's point and b moved on to the
// next point to evaluate.
const BRENT_CONVERGED: u32 = 4u;

// Whether `brent_begin` swaps the ends (b must be the end with the smaller |f|).
fn brent_swaps(fa: f32, fb: f32) -> bool {
    return abs(fa) < abs(fb);
}

// The start of `brent` on the bracket [a, b].
fn brent_begin(a: f32, fa: f32, b: f32, fb: f32) -> Brent {
    if brent_swaps(fa, fb) {
        return Brent(b, fb, a, fa, b, fb, a - b, a - b);
    }
    return Brent(a, fa, b, fb, a, fa, b - a, b - a);
}

// One iteration of `brent` to absolute tolerance `tol`, up to its evaluation. Like the
// CPU, it returns converged when the interpolated step is below tol1, unless
// `closing_step` asks for the classic final step of tol1 that closes the bracket.
fn brent_step(s: ptr<function, Brent>, tol: f32, closing_step: bool) -> u32 {
    var moves = 0u;
    if ((*s).fb > 0.0) == ((*s).fc > 0.0) && (*s).fb != 0.0 {
        (*s).c = (*s).a;
        (*s).fc = (*s).fa;
        (*s).dd = (*s).b - (*s).a;
        (*s).e = (*s).dd;
        moves |= BRENT_C_FROM_A;
    }
    if abs((*s).fc) < abs((*s).fb) {
        (*s).a = (*s).b;
        (*s).fa = (*s).fb;
        (*s).b = (*s).c;
        (*s).fb = (*s).fc;
        (*s).c = (*s).a;
        (*s).fc = (*s).fa;
        moves |= BRENT_ROTATE;
    }
    let a = (*s).a;
    let b = (*s).b;
    let c = (*s).c;
    let fa = (*s).fa;
    let fb = (*s).fb;
    let fc = (*s).fc;
    let tol1 = 2.0 * F32_EPSILON * abs(b) + 0.5 * tol;
    let xm = 0.5 * (c - b);
    if abs(xm) <= tol1 || fb == 0.0 {
        return moves | BRENT_CONVERGED;
    }
    // fa != 0 (|fa| > |fb| >= 0) and fc != 0 (|fc| >= |fb| > 0) in the divisions;
    // q == 0 makes `2 p < min(min1, min2)` false, so `p / q` is never taken then.
    var dd = (*s).dd;
    var e = (*s).e;
    if abs(e) >= tol1 && abs(fa) > abs(fb) {
        let sr = fb / fa;
        var p: f32;
        var q: f32;
        if a == c {
            p = 2.0 * xm * sr;
            q = 1.0 - sr;
        } else {
            let qq = fa / fc;
            let rr = fb / fc;
            p = sr * (2.0 * xm * qq * (qq - rr) - (b - a) * (rr - 1.0));
            q = (qq - 1.0) * (rr - 1.0) * (sr - 1.0);
        }
        if p > 0.0 {
            q = -q;
        }
        p = abs(p);
        let min1 = 3.0 * xm * q - abs(tol1 * q);
        let min2 = abs(e * q);
        if 2.0 * p < min(min1, min2) {
            e = dd;
            dd = p / q;
        } else {
            dd = xm;
            e = dd;
        }
    } else {
        dd = xm;
        e = dd;
    }
    if abs(dd) <= tol1 && !closing_step {
        // The interpolated correction is below the tolerance: b is the root to within
        // tol1 (the CPU's early return).
        return moves | BRENT_CONVERGED;
    }
    (*s).dd = dd;
    (*s).e = e;
    (*s).a = b;
    (*s).fa = fb;
    if abs(dd) > tol1 {
        (*s).b = b + dd;
    } else {
        (*s).b = b + select(-tol1, tol1, xm > 0.0);
    }
    return moves;
}
