//! The FTSMC controller (being written).
