//! The optics of RICM contact images (MODEL.md §12): layers, reflectance, spectrum, aperture.
