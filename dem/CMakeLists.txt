# dem module: see dem/src
