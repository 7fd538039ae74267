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
//! with the spacing) with an observed order between [`MIN_ORDER`] and [`MAX_ORDER`]; otherwise no
//! extrapolated value is given and the study says why.

use serde::{Deserialize, Serialize};

/// Smallest observed order accepted as asymptotic convergence.
pub const MIN_ORDER: f64 = 0.5;
/// Largest observed order accepted (twice the formal second order of the SPH interpolant: a larger
/// one means the differences shrink by accident, not by convergence).
pub const MAX_ORDER: f64 = 4.0;

/// How a quantity behaves over the three finest spacings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Behaviour {
    /// Monotone convergence with an observed order in [MIN_ORDER, MAX_ORDER]: extrapolated.
    Asymptotic,
    /// Monotone, but with an order outside that range.
    OrderOutOfRange,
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
}

/// The three-grid procedure on (spacing, value) pairs `h` and `f`, finest first.
pub fn three_grid(h: [f64; 3], f: [f64; 3]) -> Extrapolation {
    let (r21, r32) = (h[1] / h[0], h[2] / h[1]);
    let (e21, e32) = (f[1] - f[0], f[2] - f[1]);
    let none = |b| Extrapolation {
        behaviour: b,
        order: None,
        extrapolated: None,
        gci_fine: None,
    };
    let scale = f.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if e21.abs() <= 1e-12 * scale {
        return Extrapolation {
            behaviour: Behaviour::Converged,
            order: None,
            extrapolated: Some(f[0]),
            gci_fine: Some(0.0),
        };
    }
    let ratio = e32 / e21;
    if !(r21 > 1.0 && r32 > 1.0 && ratio.is_finite()) {
        return none(Behaviour::Divergent);
    }
    if ratio < 0.0 {
        return none(Behaviour::Oscillatory);
    }
    if ratio <= 1.0 {
        return none(Behaviour::Divergent);
    }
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
    if !(MIN_ORDER..=MAX_ORDER).contains(&p) {
        return Extrapolation {
            behaviour: Behaviour::OrderOutOfRange,
            order: Some(p),
            extrapolated: None,
            gci_fine: gci,
        };
    }
    Extrapolation {
        behaviour: Behaviour::Asymptotic,
        order: Some(p),
        extrapolated: Some((rp * f[0] - f[1]) / (rp - 1.0)),
        gci_fine: gci,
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
            let x = three_grid(h, series(p, h));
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
        assert_eq!(
            three_grid(h, [1.0, 1.2, 1.1]).behaviour,
            Behaviour::Oscillatory
        );
        // differences growing as the spacing shrinks
        assert_eq!(
            three_grid(h, [1.0, 1.5, 1.6]).behaviour,
            Behaviour::Divergent
        );
        // a huge apparent order: out of range, no extrapolated value
        let x = three_grid(h, [1.0, 1.001, 1.5]);
        assert_eq!(x.behaviour, Behaviour::OrderOutOfRange);
        assert!(x.extrapolated.is_none());
        let c = three_grid(h, [3.0, 3.0, 3.2]);
        assert_eq!(c.behaviour, Behaviour::Converged);
        assert_eq!(c.extrapolated, Some(3.0));
    }
}
