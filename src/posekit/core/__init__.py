"""The functional toolbox on arrays, one module per representation."""
