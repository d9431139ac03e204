//! rockfrag-fragility: placeholder.
