//! Rerun recordings.
