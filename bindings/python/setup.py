from setuptools import setup

setup(
    name="cpose",
    version="0.1.0",
    description="Python bindings (cffi) for cpose, camera pose estimation in C99",
    packages=["cpose"],
    python_requires=">=3.8",
    setup_requires=["cffi>=1.15"],
    install_requires=["cffi>=1.15", "numpy"],
    cffi_modules=["cpose_build.py:ffibuilder"],
    zip_safe=False,
)
