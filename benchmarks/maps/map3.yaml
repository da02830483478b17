# map3 (being written)
