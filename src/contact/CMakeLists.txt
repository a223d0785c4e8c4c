cordem_module(contact
  SOURCES options.cpp hertz_mindlin.cpp laws.cpp law_sweep.cpp contact_set.cpp neighbour_lists.cpp cell_grid.cpp
          wall_contact.cpp
  DEPS cordem_body)
# The law's sweep (contact/law_sweep.hpp) and the box walls' sphere lanes (wall_contact.cpp) are vectorised code.
cordem_vectorised_sources(law_sweep.cpp wall_contact.cpp)
