//! Figures (SVG) and documents: data in, documents out.
