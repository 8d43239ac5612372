from setuptools import find_packages, setup

package_name = "eaxle_plant"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["py.typed", "config/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"lib/{package_name}", ["scripts/sim"]),
        (f"share/{package_name}/config", ["eaxle_plant/config/sim.yaml"]),
    ],
    python_requires=">=3.10",
    install_requires=[
        "eaxle_params",
        "eaxle_model",
        "eaxle_runtime",
        "numpy>=1.26",
        "numba>=0.59",
        "scipy>=1.10",
        "PyYAML>=6.0",
    ],
    zip_safe=True,
    maintainer="eaxle maintainers",
    maintainer_email="maintainers@users.noreply.eaxle.example",
    description="Plant of the eaxle graph",
    license="Apache-2.0",
    tests_require=["pytest"],
)
