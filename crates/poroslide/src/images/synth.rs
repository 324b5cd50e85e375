//! Synthetic contact images with ground truth (MODEL.md §12).
