# map1 (being written)
