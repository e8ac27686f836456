pub mod compare;
pub mod plot;
