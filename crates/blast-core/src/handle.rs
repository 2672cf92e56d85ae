//! [`BodyHandle`]: how a [`BlastLoader`](crate::loading::BlastLoader) names its bodies.

use core::fmt;

/// Names a body of a [`BlastLoader`](crate::loading::BlastLoader): a generational index,
/// returned by [`BlastLoader::add_body`](crate::loading::BlastLoader::add_body).
///
/// Cheap to copy, hash and compare; ordered by slot, then generation. Once its body is removed
/// the handle is stale: every loader call that takes it returns
/// [`BlastError::UnknownHandle`](crate::BlastError::UnknownHandle), and a body added later
/// never answers to it, even in the same slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyHandle {
    pub(crate) index: u32,
    pub(crate) generation: u32,
}

impl BodyHandle {
    /// The slot: a small index, unique among the live bodies, reused after a removal (useful
    /// for a dense side table that also checks [`Self::generation`]).
    pub const fn index(self) -> u32 {
        self.index
    }

    /// How many bodies the slot held before this one.
    pub const fn generation(self) -> u32 {
        self.generation
    }

    /// The handle packed in a `u64` (for an engine's user data): generation in the high half,
    /// index in the low half.
    pub const fn to_bits(self) -> u64 {
        ((self.generation as u64) << 32) | self.index as u64
    }

    /// The handle [`Self::to_bits`] packed. Any `u64` gives a handle; one the loader did not
    /// issue is rejected by every call that takes it.
    pub const fn from_bits(bits: u64) -> Self {
        Self {
            index: bits as u32,
            generation: (bits >> 32) as u32,
        }
    }
}

impl fmt::Display for BodyHandle {
    /// `index` `v` `generation`, for example `3v1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}v{}", self.index, self.generation)
    }
}
