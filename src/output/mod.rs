//! Files people open: ParaView fields and CSV tables, all written atomically.

pub mod vtu;
