add_subdirectory(reebtool)
