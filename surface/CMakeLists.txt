# surface module: see surface/src
