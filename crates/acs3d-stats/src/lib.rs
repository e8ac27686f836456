//! Stats placeholder.
