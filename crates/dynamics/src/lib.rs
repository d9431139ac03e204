//! rockfrag-dynamics: placeholder.
