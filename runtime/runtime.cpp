// The runtime library: see network.h
