//! The TCIPC plant (being written).
