//! The canonical formatter (filled in below).
