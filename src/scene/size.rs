//! The one place that estimates how large a run is before anything is allocated: particles of an
//! SPH scene (the lattice points of each body's bounding box at the spacing) and atoms of an MD
//! scene (each body's volume at the close-packed density of its lattice), against the memory this
//! machine has available. A scene over the bound is refused with the estimate, so a spacing of
//! 20 nm or a lattice constant of 0.01 Å never reaches the allocator.

/// Memory of one SPH particle over a run, bytes: state, neighbour lists, mirror images and
/// output buffers (measured: about 2.8 KB per particle on the default impact, rounded up).
pub const SPH_BYTES_PER_PARTICLE: f64 = 4096.0;
/// Memory of one MD atom over a run, bytes (state, neighbour list with its skin, outputs).
pub const MD_BYTES_PER_ATOM: f64 = 2048.0;
/// Share of the available memory a run may plan to use.
pub const MEMORY_SHARE: f64 = 0.8;

/// Memory available to a new process (bytes): `MemAvailable` of /proc/meminfo, or 8 GiB where
/// that cannot be read.
pub fn available_bytes() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(8.0 * (1u64 << 30) as f64, |kb| kb * 1024.0)
}

/// How many items of `bytes_each` the run may hold.
pub fn max_items(bytes_each: f64) -> f64 {
    MEMORY_SHARE * available_bytes() / bytes_each
}

/// Lattice points of spacing `dx` (m) in a box of extents `ext` (m) in `dim` dimensions: an
/// upper bound of the particles a shape with that bounding box fills.
pub fn lattice_points(ext: [f64; 3], dx: f64, dim: usize) -> f64 {
    (0..dim)
        .map(|d| (ext[d].max(0.0) / dx).floor() + 1.0)
        .product()
}

/// A size in bytes for messages (GB or TB).
pub fn bytes(b: f64) -> String {
    if b >= 1e12 {
        format!("{:.3e} TB", b / 1e12)
    } else {
        format!("{:.1} GB", b / 1e9)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_holds_its_lattice_points_and_memory_is_read() {
        assert_eq!(lattice_points([10e-6, 10e-6, 10e-6], 1e-6, 3), 1331.0);
        assert_eq!(lattice_points([10e-6, 5e-6, 99.0], 1e-6, 2), 66.0);
        assert!(available_bytes() > 1e8);
        assert!(max_items(SPH_BYTES_PER_PARTICLE) > 1e4);
        assert_eq!(bytes(2.5e9), "2.5 GB");
    }
}
