reeb_add_module(morse DEPENDS geodesics)
