# map2 (being written)
