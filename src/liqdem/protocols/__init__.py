"""The paper's protocols: sample preparation, monotonic and cyclic undrained tests."""
