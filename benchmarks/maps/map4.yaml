# map4 (being written)
