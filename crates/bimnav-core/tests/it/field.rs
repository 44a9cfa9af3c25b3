// field, occupancy and metrics oracles (to be written)
