reeb_add_module(skeleton DEPENDS reebgraph morse mesh PRIVATE_LIBS FFTW3::fftw3)
