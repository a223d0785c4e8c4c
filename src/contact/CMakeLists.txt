cordem_module(contact
  SOURCES options.cpp hertz_mindlin.cpp laws.cpp cell_grid.cpp wall_contact.cpp
  DEPS cordem_body)
