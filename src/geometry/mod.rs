//! 3D geometry (being written).
