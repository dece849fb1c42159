# optimize module: see optimize/src
