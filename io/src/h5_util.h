#pragma once
// The HDF5 helpers are public (silosense/io/h5_util.h) so that surface/ reads its files the same
// guarded way; io/ sources keep including them by this name.
#include "silosense/io/h5_util.h"
