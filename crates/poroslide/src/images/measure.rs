//! Measuring the contact in an image: apex, front and rear radius, contact line (MODEL.md §12).
