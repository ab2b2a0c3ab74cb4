//! nyquist-pbrt: reads pbrt-v1/v2/v3 scene files into a nyquist scene description.
