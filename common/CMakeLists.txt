# Every component folder below this one (cmake/BolterComponents.cmake).
bolter_add_components()
