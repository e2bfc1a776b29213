# The build's version for firmware/version.cpp: build/<arch>/gen/version.h, rewritten only when
# `git describe` changes, so an unchanged tree does not rebuild.
GIT_VERSION := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
VERSION_H   := $(BUILD)/gen/version.h
.PHONY: version-force
$(VERSION_H): version-force
	@mkdir -p $(@D)
	@printf '#define SOCCER_VERSION "%s"\n' '$(GIT_VERSION)' > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@
$(BUILD)/obj/firmware/version.o: $(VERSION_H)
$(BUILD)/obj/firmware/version.o: CPPFLAGS += -I$(BUILD)/gen
