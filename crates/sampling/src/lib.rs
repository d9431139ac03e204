//! rockfrag-sampling: placeholder.
