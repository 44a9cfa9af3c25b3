// search oracles (to be written)
