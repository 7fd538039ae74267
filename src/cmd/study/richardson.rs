//! Richardson extrapolation of a quantity computed at three particle spacings, with the observed
//! order of convergence and Roache's grid convergence index (Roache 1994, J. Fluids Eng. 116;
//! the three-grid procedure for unequal refinement ratios of Celik, Ghia, Roache, Freitas,
//! Coleman & Raad 2008, J. Fluids Eng. 130, 078001; docs/references.md).
//!
//! With spacings h1 < h2 < h3 (finest first), values f1, f2, f3, ratios r21 = h2/h1,
//! r32 = h3/h2 and differences ε21 = f2 − f1, ε32 = f3 − f2:
//!
//! ```text
//! p = |ln|ε32/ε21| + q(p)| / ln r21,   q(p) = ln((r21^p − s)/(r32^p − s)),   s = sign(ε32/ε21)
//! f_ext = (r21^p f1 − f2)/(r21^p − 1)
//! GCI_fine = 1.25 |(f1 − f2)/f1| / (r21^p − 1)
//! ```
//!
//! (p by fixed-point iteration, exact in one step for r21 = r32). The quantity is taken to be in
//! the asymptotic range when it converges monotonically (0 < ε21/ε32 < 1: the differences shrink
//! with the spacing) with an observed order between [`MIN_ORDER`] and [`MAX_ORDER`], and the
//! extrapolation is a small correction of the finest value: GCI_fine at most [`MAX_GCI`] and the
//! extrapolated value on the same side of zero as the three values. Otherwise no extrapolated
//! value is given and the study says why. Every result carries the relative spread of the three
//! values, (max − min)/|f1|, the only uncertainty an oscillating quantity has.

use serde::{Deserialize, Serialize};

/// Smallest observed order accepted as asymptotic convergence.
pub const MIN_ORDER: f64 = 0.5;
/// Largest observed order accepted (twice the formal second order of the SPH interpolant: a larger
/// one means the differences shrink by accident, not by convergence).
pub const MAX_ORDER: f64 = 4.0;
/// Largest fine-grid convergence index accepted: beyond it the extrapolation moves the finest
/// value by more than a fifth (GCI = 1.25 × the relative correction), the finest spacing is not
/// close enough to the limit for the power law to be trusted, and the extrapolated value is no
/// reference (a monotone triplet with a low order and large steps can extrapolate anywhere).
pub const MAX_GCI: f64 = 0.25;

/// How a quantity behaves over the three finest spacings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Behaviour {
    /// Monotone convergence with an observed order in [MIN_ORDER, MAX_ORDER]: extrapolated.
    Asymptotic,
    /// Monotone, but with an order outside that range.
    OrderOutOfRange,
    /// Monotone with an order in range, but the extrapolation is a large correction (GCI above
    /// [MAX_GCI], or a change of sign): the finest spacing is too far from the limit.
    FarFromLimit,
    /// The differences change sign.
    Oscillatory,
    /// The differences grow as the spacing shrinks.
    Divergent,
    /// The value does not change between the two finest spacings (nothing to extrapolate; the
    /// finest value is the answer to round-off).
    Converged,
}

impl Behaviour {
    /// Words for tables.
    pub fn describe(self) -> &'static str {
        match self {
            Behaviour::Asymptotic => "in the asymptotic range",
            Behaviour::OrderOutOfRange => "monotone, order outside 0.5-4",
            Behaviour::FarFromLimit => "monotone, GCI above 25 %",
            Behaviour::Oscillatory => "oscillatory",
            Behaviour::Divergent => "diverging",
            Behaviour::Converged => "unchanged between the two finest",
        }
    }
}

/// The result of the three-grid procedure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extrapolation {
    pub behaviour: Behaviour,
    /// Observed order p (None when the differences change sign or vanish).
    pub order: Option<f64>,
    /// Richardson-extrapolated value (only in the asymptotic range, or the finest value when
    /// converged).
    pub extrapolated: Option<f64>,
    /// Grid convergence index of the finest spacing, relative (1.25 safety factor).
    pub gci_fine: Option<f64>,
    /// Relative spread of the three values, (max − min)/|finest| (None when the finest is 0).
    #[serde(default)]
    pub spread: Option<f64>,
}

/// The three-grid procedure on (spacing, value) pairs `h` and `f`, finest first. None unless the
/// spacings strictly increase (equal spacings are no refinement) and all six numbers are finite.
pub fn three_grid(h: [f64; 3], f: [f64; 3]) -> Option<Extrapolation> {
    if !(h.iter().chain(&f).all(|x| x.is_finite()) && h[0] > 0.0 && h[0] < h[1] && h[1] < h[2]) {
        return None;
    }
    let (r21, r32) = (h[1] / h[0], h[2] / h[1]);
    let (e21, e32) = (f[1] - f[0], f[2] - f[1]);
    let (lo, hi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), &x| {
            (l.min(x), u.max(x))
        });
    let spread = (f[0] != 0.0).then(|| (hi - lo) / f[0].abs());
    let none = |b| Extrapolation {
        behaviour: b,
        order: None,
        extrapolated: None,
        gci_fine: None,
        spread,
    };
    let scale = lo.abs().max(hi.abs());
    if e21.abs() <= 1e-12 * scale {
        return Some(Extrapolation {
            behaviour: Behaviour::Converged,
            order: None,
            extrapolated: Some(f[0]),
            gci_fine: Some(0.0),
            spread,
        });
    }
    let ratio = e32 / e21;
    Some(if ratio < 0.0 {
        none(Behaviour::Oscillatory)
    } else if ratio <= 1.0 {
        none(Behaviour::Divergent)
    } else {
        monotone(r21, r32, ratio, f, spread)
    })
}

/// The observed order and extrapolation of a monotonically converging triplet (ε32/ε21 > 1).
fn monotone(r21: f64, r32: f64, ratio: f64, f: [f64; 3], spread: Option<f64>) -> Extrapolation {
    let e21 = f[1] - f[0];
    // fixed-point iteration of Celik et al. 2008 (s = 1 here)
    let mut p = ratio.ln() / r21.ln();
    for _ in 0..100 {
        let q = ((r21.powf(p) - 1.0) / (r32.powf(p) - 1.0)).ln();
        let next = (ratio.ln() + q).abs() / r21.ln();
        if !next.is_finite() {
            break;
        }
        let done = (next - p).abs() <= 1e-12 * p.max(1.0);
        p = next;
        if done {
            break;
        }
    }
    let rp = r21.powf(p);
    let gci = (f[0] != 0.0).then(|| 1.25 * (e21 / f[0]).abs() / (rp - 1.0));
    let ext = (rp * f[0] - f[1]) / (rp - 1.0);
    let behaviour = if !(MIN_ORDER..=MAX_ORDER).contains(&p) {
        Behaviour::OrderOutOfRange
    } else if !gci.is_some_and(|g| g <= MAX_GCI) || ext * f[0] <= 0.0 {
        Behaviour::FarFromLimit
    } else {
        Behaviour::Asymptotic
    };
    Extrapolation {
        behaviour,
        order: Some(p),
        extrapolated: (behaviour == Behaviour::Asymptotic).then_some(ext),
        gci_fine: gci,
        spread,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(p: f64, h: [f64; 3]) -> [f64; 3] {
        h.map(|h| 2.0 + 0.3 * h.powf(p))
    }

    #[test]
    fn recovers_order_and_limit_of_a_power_law_with_unequal_ratios() {
        for p in [1.0, 1.5, 2.0] {
            let h = [1.0, 1.25, 1.75];
            let x = three_grid(h, series(p, h)).unwrap();
            assert_eq!(x.behaviour, Behaviour::Asymptotic);
            assert!((x.order.unwrap() - p).abs() < 1e-9, "{x:?}");
            assert!((x.extrapolated.unwrap() - 2.0).abs() < 1e-9, "{x:?}");
            // GCI: 1.25 times the relative error of the finest against the limit
            let e = (2.3 - 2.0) / 2.3;
            assert!((x.gci_fine.unwrap() - 1.25 * e).abs() < 1e-9, "{x:?}");
        }
    }

    #[test]
    fn says_when_a_quantity_is_not_converging() {
        let h = [1.0, 1.5, 2.0];
        let g = |f| three_grid(h, f).unwrap();
        let o = g([1.0, 1.2, 1.1]);
        assert_eq!(o.behaviour, Behaviour::Oscillatory);
        assert!((o.spread.unwrap() - 0.2).abs() < 1e-12, "{o:?}");
        // differences growing as the spacing shrinks
        assert_eq!(g([1.0, 1.5, 1.6]).behaviour, Behaviour::Divergent);
        // a huge apparent order: out of range, no extrapolated value
        let x = g([1.0, 1.001, 1.5]);
        assert_eq!(x.behaviour, Behaviour::OrderOutOfRange);
        assert!(x.extrapolated.is_none());
        let c = g([3.0, 3.0, 3.2]);
        assert_eq!(c.behaviour, Behaviour::Converged);
        assert_eq!(c.extrapolated, Some(3.0));
    }

    #[test]
    fn a_large_correction_is_no_reference() {
        // a monotone triplet with a low order and big steps (an SPH crater depth of 6.1, 7.9,
        // 10.2 um at 1.25, 1.5, 2 um): the power law would put the limit near 0.7 um
        let x = three_grid([1.25, 1.5, 2.0], [6.14, 7.89, 10.18]).unwrap();
        assert!((MIN_ORDER..=MAX_ORDER).contains(&x.order.unwrap()), "{x:?}");
        assert!(x.gci_fine.unwrap() > MAX_GCI, "{x:?}");
        assert_eq!(x.behaviour, Behaviour::FarFromLimit);
        assert!(x.extrapolated.is_none());
        // the same steps a hundred times smaller are a small correction
        let y = three_grid([1.25, 1.5, 2.0], [6.14, 6.1575, 6.1804]).unwrap();
        assert_eq!(y.behaviour, Behaviour::Asymptotic, "{y:?}");
    }

    #[test]
    fn refuses_spacings_that_do_not_refine() {
        assert!(three_grid([1.0, 1.0, 2.0], [1.0, 1.1, 1.3]).is_none());
        assert!(three_grid([2.0, 1.5, 1.0], [1.0, 1.1, 1.3]).is_none());
        assert!(three_grid([1.0, 1.5, 2.0], [1.0, f64::NAN, 1.3]).is_none());
    }
}
