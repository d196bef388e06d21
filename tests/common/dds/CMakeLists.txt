# Real Fast DDS on loopback, inside each test process.
