reeb_add_module(mesh PUBLIC_LIBS Eigen3::Eigen)
