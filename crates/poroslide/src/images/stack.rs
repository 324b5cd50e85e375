//! Reading and writing image stacks: multi-page TIFF, folders of TIFF or PNG frames.
