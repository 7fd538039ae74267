//! When the next sample of a periodic output is due.

/// The first time of the schedule `next + k·interval` (k = 0, 1, ...) after `t` (all in s). In one
/// step, not a loop, so it cannot hang, and always strictly later than `t`, even when `interval`
/// is below the resolution of `t` (the next representable time then), so a caller that samples
/// while `t >= next` cannot sample twice at one time. A non-positive or non-finite `interval`
/// gives +inf (never again); scene readers refuse such intervals before a run starts.
pub fn next_after(next: f64, t: f64, interval: f64) -> f64 {
    if next > t {
        return next;
    }
    if !(interval > 0.0 && interval.is_finite()) {
        return f64::INFINITY;
    }
    let k = ((t - next) / interval).floor() + 1.0;
    let n = next + k * interval;
    if n > t {
        n
    } else {
        (t + interval).max(t.next_up())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_next_time_is_the_first_of_the_schedule_after_t_and_always_later() {
        assert_eq!(next_after(1.0, 0.5, 1.0), 1.0);
        assert_eq!(next_after(1.0, 1.0, 1.0), 2.0);
        assert_eq!(next_after(1.0, 3.5, 1.0), 4.0);
        // an interval far below the resolution of t: the next representable time, at once
        let t = 6.0e-8;
        let n = next_after(1e-30, t, 1e-30);
        assert!(n > t && n <= t.next_up().max(t + 1e-30));
        assert_eq!(next_after(0.0, 1.0, 0.0), f64::INFINITY);
        assert_eq!(next_after(0.0, 1.0, f64::NAN), f64::INFINITY);
    }
}
