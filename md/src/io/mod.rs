//! Input and output: extxyz frames, LAMMPS data files, decks, dumps and logs, scratch folders.
pub mod extxyz;
pub mod lammps;
pub mod scratch;

/// The most elements a reader allocates ahead on the word of a count read from a file (a header's
/// atom or value count); beyond it vectors grow with what is actually read, so a hostile count
/// fails at the end of the file instead of in the allocator.
pub const PREALLOCATE_MAX: usize = 1 << 16;
